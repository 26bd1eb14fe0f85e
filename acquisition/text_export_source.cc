#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>

#include "acquisition/number_text.h"
#include "acquisition/quantity.h"
#include "acquisition/sources.h"
#include "acquisition/timestamp.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/suggest.h"

namespace drillkit::acquisition {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kRowsForRate = 200;
constexpr double kMinStepS = 1e-6;
constexpr double kMaxGapS = 3600.0;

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
    // Rate: given, or the median interval of the first rows.
    while (pending_.size() < kRowsForRate) {
      Row row;
      if (!ParseRow(row)) break;
      pending_.push_back(std::move(row));
    }
    if (pending_.empty()) {
      throw InputError(path, "line " + std::to_string(line_number_), "expected data rows");
    }
    if (rate_hz) {
      step_s_ = 1.0 / *rate_hz;
    } else {
      std::vector<double> intervals;
      for (std::size_t i = 1; i < pending_.size(); ++i) {
        intervals.push_back(pending_[i].index - pending_[i - 1].index);
      }
      if (intervals.empty()) {
        throw InputError(path, "line " + std::to_string(line_number_),
                         "expected at least two rows to find the sample interval");
      }
      std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2,
                       intervals.end());
      step_s_ = intervals[intervals.size() / 2];
    }
    if (!(step_s_ >= kMinStepS && step_s_ <= kMaxGapS)) {
      throw InputError(path, "line " + std::to_string(line_number_),
                       "expected a sample interval from 1e-6 s to 3600 s, got " +
                           std::to_string(step_s_) + " s");
    }
    info_.sample_rate_hz = 1.0 / step_s_;
    origin_ = pending_.front().index;
  }

  const SourceInfo& info() const override { return info_; }

  std::size_t Read(std::size_t frames,
                   std::vector<double>& values,
                   std::vector<double>& index) override {
    values.clear();
    index.clear();
    const std::size_t width = static_cast<std::size_t>(info_.channels);
    if (info_.depth_indexed) {
      Row row;
      while (index.size() < frames && ParseRow(row)) {
        index.push_back(row.index * depth_factor_);
        values.insert(values.end(), row.values.begin(), row.values.end());
      }
      return index.size();
    }
    // Resample onto t_k = k step: interpolate between the rows around t_k.
    while (index.size() < frames) {
      const double t = origin_ + static_cast<double>(grid_) * step_s_;
      if (!EnsureBracket()) {
        // The last row itself is a grid point when it falls on one.
        if (pending_.size() != 1 || std::abs(t - pending_[0].index) > 1e-6 * step_s_) break;
        values.insert(values.end(), pending_[0].values.begin(), pending_[0].values.end());
        index.push_back(t - origin_);
        ++grid_;
        pending_.clear();
        continue;
      }
      const Row& a = pending_[0];
      const Row& b = pending_[1];
      const bool gap = b.index - a.index > 2.0 * step_s_ * (1.0 + 1e-9);
      if (gap && (gaps_.empty() || gaps_.back().second != b.index - origin_)) {
        gaps_.emplace_back(a.index - origin_, b.index - origin_);
      }
      const double w = (t - a.index) / (b.index - a.index);
      for (std::size_t c = 0; c < width; ++c) {
        values.push_back(gap ? kNaN : a.values[c] + w * (b.values[c] - a.values[c]));
      }
      index.push_back(t - origin_);
      ++grid_;
    }
    return index.size();
  }

 private:
  struct Row {
    double index = 0.0;
    std::vector<double> values;
  };

  // Makes pending_[0].index <= t_grid < pending_[1].index (or == at the very end).
  bool EnsureBracket() {
    const double t = origin_ + static_cast<double>(grid_) * step_s_;
    while (true) {
      while (pending_.size() < 2) {
        Row row;
        if (!ParseRow(row)) break;
        pending_.push_back(std::move(row));
      }
      if (pending_.size() < 2) return false;
      if (t < pending_[1].index) return t >= pending_[0].index;
      pending_.pop_front();
    }
  }

  bool NextLine(std::string& line) {
    while (!ended_ && ReadBoundedLine(in_, line, info_.path, line_number_ + 1)) {
      ++line_number_;
      const std::string_view trimmed = TrimCell(line);
      if (trimmed.empty()) continue;
      if (!layout_.data_until.empty() && trimmed == layout_.data_until) break;
      return true;
    }
    ended_ = true;
    return false;
  }

  void SkipPast(const std::string& marker, const char* what) {
    std::string line;
    while (ReadBoundedLine(in_, line, info_.path, line_number_ + 1)) {
      ++line_number_;
      if (TrimCell(line) == marker) return;
    }
    throw InputError(info_.path, "line " + std::to_string(line_number_),
                     std::string("expected ") + what + " \"" + marker + "\", reached the end");
  }

  bool ParseRow(Row& row) {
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
    if (have_previous_ && !(row.index > previous_index_) && !info_.depth_indexed) {
      throw InputError(info_.path, place + ", column " + std::to_string(index_column_ + 1),
                       "expected time to increase, but it goes from " +
                           std::to_string(previous_index_) + " to " + std::to_string(row.index));
    }
    // A break longer than an hour is two logs; resampling across it would make up samples
    // for all of it (a time of 1e308 would never end).
    if (have_previous_ && !info_.depth_indexed && row.index - previous_index_ > kMaxGapS) {
      throw InputError(
          info_.path, place + ", column " + std::to_string(index_column_ + 1),
          "expected rows at most 3600 s apart (drillkit's limit), but time jumps from " +
              std::to_string(previous_index_) + " s to " + std::to_string(row.index) + " s");
    }
    if (step_s_ > 0.0 && !info_.depth_indexed &&
        (row.index - origin_) / step_s_ > static_cast<double>(kMaxSamplesPerChannel)) {
      throw InputError(info_.path, place + ", column " + std::to_string(index_column_ + 1),
                       "expected at most " + std::to_string(kMaxSamplesPerChannel) +
                           " samples per channel (drillkit's limit), the log runs past them");
    }
    have_previous_ = true;
    previous_index_ = row.index;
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
  double step_s_ = 0.0;
  double origin_ = 0.0;
  std::int64_t grid_ = 0;
  std::deque<Row> pending_;
  bool ended_ = false;  // the end marker or the end of the file was reached
  bool have_previous_ = false;
  double previous_index_ = 0.0;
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

bool IsTextExport(const std::string& path) {
  const std::string extension = LowerExtension(path);
  return extension == ".csv" || extension == ".txt" || extension == ".tsv" || extension == ".guh";
}

bool IsLas(const std::string& path) {
  return LowerExtension(path) == ".las";
}

std::unique_ptr<SampleSource> OpenRecording(const std::string& path, const ChannelMap& map) {
  if (IsTextExport(path) || IsLas(path)) {
    std::vector<std::string> columns;
    for (const ChannelSpec& channel : map.channels) {
      if (channel.column && channel.quantity != Quantity::kUnused &&
          channel.quantity != Quantity::kVoice) {
        columns.push_back(*channel.column);
      }
    }
    if (IsLas(path)) return OpenLas(path, columns);
    return OpenTextExport(path, map.csv, map.sample_rate_hz, columns);
  }
  return OpenSoundFile(path, map.samples_are_counts);
}

}  // namespace drillkit::acquisition
