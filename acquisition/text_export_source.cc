#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "acquisition/number_text.h"
#include "acquisition/quantity.h"
#include "acquisition/row_resampler.h"
#include "acquisition/sources.h"
#include "acquisition/timestamp.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/suggest.h"

namespace drillkit::acquisition {
namespace {

class TextExportSource final : public SampleSource {
 public:
  TextExportSource(const std::string& path,
                   const CsvLayout& layout,
                   std::optional<double> rate_hz,
                   const std::vector<std::string>& wanted)
      : layout_(layout), in_(path, std::ios::binary) {
    info_.path = path;
    if (!in_) throw InputError(path, "", "cannot open the file for reading");
    std::string line;
    if (!layout_.header_after.empty()) SkipPast(layout_.header_after, "the header marker");
    if (!NextLine(line))
      throw InputError(path, "line 1", "expected a header row, got an empty file");
    const std::size_t header_line = line_number_;
    if (header_line == 1) StripByteOrderMark(line);
    delimiter_ = layout_.delimiter != '\0' ? layout_.delimiter : DetectDelimiter(line);
    const std::vector<std::string> header = SplitRow(AsUtf8(line), delimiter_);
    width_ = header.size();
    std::vector<std::string> units;
    if (layout_.units_row) {
      if (!NextLine(line))
        throw InputError(path, "line " + std::to_string(line_number_ + 1), "expected a units row");
      units = SplitRow(AsUtf8(line), delimiter_);
    }
    const auto index_it = std::find(header.begin(), header.end(), layout_.index_column);
    if (index_it == header.end()) {
      throw InputError(path, "line " + std::to_string(header_line),
                       "expected an index column \"" + layout_.index_column + "\" in the header");
    }
    index_column_ = static_cast<std::size_t>(index_it - header.begin());
    info_.index_name = layout_.index_column;
    info_.index_unit = layout_.index == CsvLayout::Index::kDepth ? layout_.index_unit
                       : index_column_ < units.size()            ? units[index_column_]
                                                                 : "";
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (i == index_column_) continue;
      info_.column_names.push_back(header[i]);
      info_.column_units.push_back(i < units.size() ? units[i] : "");
    }
    // Only the wanted columns are parsed; the others may hold anything.
    for (const std::string& name : wanted) {
      const auto it = std::find(header.begin(), header.end(), name);
      if (it == header.end() || it == index_it) {
        throw InputError(
            path, "line " + std::to_string(header_line),
            "expected a column \"" + name + "\" in the header" + DidYouMean(name, header));
      }
      wanted_columns_.push_back(static_cast<std::size_t>(it - header.begin()));
    }
    if (!layout_.data_after.empty()) SkipPast(layout_.data_after, "the data marker");
    info_.channels = static_cast<int>(wanted_columns_.size());
    info_.depth_indexed = layout_.index == CsvLayout::Index::kDepth;
    info_.format = std::string("delimited text, '") +
                   (delimiter_ == '\t' ? "\\t" : std::string(1, delimiter_)) + "' separated, " +
                   (info_.depth_indexed ? "depth-indexed" : "time-indexed");
    if (info_.depth_indexed) {
      depth_factor_ = ConversionToInternal(Quantity::kHoleDepth, layout_.index_unit)->factor;
      return;
    }
    resampler_.emplace([this](IndexedRow& row) { return ParseRow(row); }, rate_hz, path,
                       [this] {
                         return "line " + std::to_string(line_number_) + ", column " +
                                std::to_string(index_column_ + 1);
                       });
    info_.sample_rate_hz = 1.0 / resampler_->step_s();
  }

  const SourceInfo& info() const override { return info_; }

  std::size_t Read(std::size_t frames,
                   std::vector<double>& values,
                   std::vector<double>& index) override {
    const std::size_t width = static_cast<std::size_t>(info_.channels);
    if (info_.depth_indexed) {
      values.clear();
      index.clear();
      IndexedRow row;
      while (index.size() < frames && ParseRow(row)) {
        index.push_back(row.index * depth_factor_);
        values.insert(values.end(), row.values.begin(), row.values.end());
      }
      return index.size();
    }
    return resampler_->Read(frames, width, values, index, gaps_);
  }

 private:
  bool NextLine(std::string& line) {
    while (!ended_ && ReadBoundedLine(in_, line, info_.path, line_number_ + 1)) {
      ++line_number_;
      const std::string_view trimmed = TrimCell(line);
      if (trimmed.empty()) continue;
      // Markers compare as text, the line read as UTF-8 as the map's JSON holds it.
      if (!layout_.data_until.empty() && AsUtf8(trimmed) == layout_.data_until) break;
      return true;
    }
    ended_ = true;
    return false;
  }

  void SkipPast(const std::string& marker, const char* what) {
    std::string line;
    while (ReadBoundedLine(in_, line, info_.path, line_number_ + 1)) {
      ++line_number_;
      if (AsUtf8(TrimCell(line)) == marker) return;
    }
    throw InputError(info_.path, "line " + std::to_string(line_number_),
                     std::string("expected ") + what + " \"" + marker + "\", reached the end");
  }

  // The next row: its index (time in s, or depth in the index unit) and the wanted values.
  bool ParseRow(IndexedRow& row) {
    std::string line;
    if (!NextLine(line)) return false;
    const std::vector<std::string> cells = SplitRow(line, delimiter_);
    const std::string place = "line " + std::to_string(line_number_);
    if (cells.size() != width_) {
      throw InputError(info_.path, place,
                       "expected " + std::to_string(width_) + " cells as in the header, got " +
                           std::to_string(cells.size()));
    }
    row.values.clear();
    {
      const std::size_t c = index_column_;
      const std::optional<double> index = layout_.index == CsvLayout::Index::kTimestamp
                                              ? ParseTimestamp(cells[c])
                                              : ParseCell(cells[c], delimiter_);
      if (!index || !std::isfinite(*index)) {
        throw InputError(
            info_.path,
            place + ", column " + std::to_string(c + 1) + " (" + layout_.index_column + ")",
            std::string("expected ") +
                (layout_.index == CsvLayout::Index::kTimestamp ? "a timestamp" : "a number") +
                ", got \"" + cells[c] + "\"");
      }
      row.index = *index;
    }
    for (const std::size_t c : wanted_columns_) {
      const std::optional<double> value = ParseCell(cells[c], delimiter_);
      if (!value) {
        const std::size_t column = c < index_column_ ? c : c - 1;
        throw InputError(
            info_.path,
            place + ", column " + std::to_string(c + 1) + " (" + info_.column_names[column] + ")",
            "expected a number, got \"" + cells[c] + "\"");
      }
      row.values.push_back(*value);
    }
    return true;
  }

  CsvLayout layout_;
  std::ifstream in_;
  SourceInfo info_;
  char delimiter_ = ',';
  std::size_t width_ = 0;
  std::size_t index_column_ = 0;
  std::vector<std::size_t> wanted_columns_;  // file columns parsed, in the caller's order
  std::size_t line_number_ = 0;
  double depth_factor_ = 1.0;
  std::optional<RowResampler> resampler_;  // time-indexed logs
  bool ended_ = false;                     // the end marker or the end of the file was reached
};

}  // namespace

std::unique_ptr<SampleSource> OpenTextExport(const std::string& path,
                                             const CsvLayout& layout,
                                             std::optional<double> rate_hz,
                                             const std::vector<std::string>& columns) {
  return std::make_unique<TextExportSource>(path, layout, rate_hz, columns);
}

namespace {
std::string LowerExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}
}  // namespace

void RequireAtMostWholeFileBytes(const std::string& path) {
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  if (!error && bytes > kMaxWholeFileBytes) {
    throw InputError(path, "",
                     "expected a file of at most " + std::to_string(kMaxWholeFileBytes >> 20) +
                         " MiB (drillkit's limit for a file read whole), got " +
                         std::to_string(bytes >> 20) + " MiB");
  }
}

bool IsTextExport(const std::string& path) {
  const std::string extension = LowerExtension(path);
  return extension == ".csv" || extension == ".txt" || extension == ".tsv" || extension == ".guh";
}

bool IsLas(const std::string& path) {
  return LowerExtension(path) == ".las";
}

bool IsDiggs(const std::string& path) {
  return LowerExtension(path) == ".xml";
}

std::unique_ptr<SampleSource> OpenRecording(const std::string& path, const ChannelMap& map) {
  if (IsTextExport(path) || IsLas(path) || IsDiggs(path)) {
    std::vector<std::string> columns;
    for (const ChannelSpec& channel : map.channels) {
      if (channel.column && channel.quantity != Quantity::kUnused &&
          channel.quantity != Quantity::kVoice) {
        columns.push_back(*channel.column);
      }
    }
    if (IsLas(path)) return OpenLas(path, columns);
    if (IsDiggs(path)) return OpenDiggs(path, columns, map.sample_rate_hz);
    return OpenTextExport(path, map.csv, map.sample_rate_hz, columns);
  }
  return OpenSoundFile(path, map.samples_are_counts);
}

}  // namespace drillkit::acquisition
