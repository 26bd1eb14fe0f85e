#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "acquisition/recording.h"
#include "acquisition/survey.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"

namespace drillkit::cli {
namespace {

struct InspectOptions {
  std::string recording_path;
  std::string map_path;
};

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  std::int64_t finite = 0;
  void Add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
    sum += v;
    ++finite;
  }
};

std::string SpanText(const acquisition::InvalidSpan& span, bool depth_indexed) {
  const std::string unit = depth_indexed ? " ft" : " s";
  return std::string(acquisition::ProblemName(span.problem)) + " " + Fixed(span.start_s, 2) + "-" +
         Fixed(span.end_s, 2) + unit;
}

std::string IndexLine(const acquisition::FileSurvey& s) {
  if (!s.has_index) return "none: no time or depth column";
  const std::string name = "\"" + s.index_name + "\", ";
  const std::string rows = std::to_string(s.rows) + " rows";
  if (s.rows == 0) return name + "no rows";
  if (s.depth_indexed) {
    return name + "depth in " + s.index_unit + ", " + rows + ", " + Significant(s.first_index) +
           " to " + Significant(s.last_index) + " " + s.index_unit + ", median step " +
           Significant(s.median_step) + " " + s.index_unit;
  }
  const bool stamps = s.layout.index == acquisition::CsvLayout::Index::kTimestamp &&
                      s.kind == acquisition::FileSurvey::Kind::kText;
  std::string line = name + (stamps ? "timestamps, " : "time in s, ") + rows + " over " +
                     Significant(s.last_index - s.first_index) + " s";
  if (s.sample_rate_hz > 0.0) {
    line += ", median step " + Significant(1.0 / s.sample_rate_hz) + " s (" +
            Significant(s.sample_rate_hz) + " Hz)";
  }
  return line;
}

// Without a map: what the file holds, each column with its unit, range and a guess.
void PrintSurvey(const std::string& path) {
  const acquisition::FileSurvey s = acquisition::SurveyRecording(path);
  const bool is_sound = s.kind == acquisition::FileSurvey::Kind::kSound;
  std::cout << path << "\n"
            << "  format:   " << s.format << "\n"
            << "  index:    " << IndexLine(s) << "\n"
            << "  columns:  " << s.columns.size() + (is_sound || !s.has_index ? 0 : 1)
            << (is_sound ? " channels" : " in the file") << "\n"
            << "  map:      none; \"drillkit map draft " << path
            << " -o MAP\" drafts one from the guesses below\n";
  for (const std::string& note : s.notes) std::cout << "  note:     " << note << "\n";
  std::cout << "\n";
  TextTable table({"column", "unit", "unit from", "min", "mean", "max", "missing", "guess", "why"});
  for (const acquisition::ColumnSurvey& c : s.columns) {
    const bool any = c.numbers > 0;
    table.AddRow({c.name.empty() ? "(no name)" : c.name, c.unit.empty() ? "-" : c.unit,
                  c.unit_from.empty() ? "none given" : c.unit_from,
                  any ? Significant(c.low, 5) : "-",
                  any ? Significant(c.sum / static_cast<double>(c.numbers), 5) : "-",
                  any ? Significant(c.high, 5) : "-", Fixed(100.0 * c.MissingShare(), 1) + "%",
                  c.guess == acquisition::Quantity::kUnused
                      ? "-"
                      : std::string(acquisition::QuantityName(c.guess)),
                  c.why});
  }
  table.Print(std::cout);
}

void RunInspect(const InspectOptions& o) {
  if (o.map_path.empty() && std::filesystem::exists(o.recording_path) &&
      !std::filesystem::exists(acquisition::SidecarMapPath(o.recording_path))) {
    PrintSurvey(o.recording_path);
    return;
  }
  const std::string map_path = acquisition::ResolveChannelMap(o.recording_path, o.map_path);
  const acquisition::ChannelMap map = acquisition::ReadChannelMap(map_path);
  acquisition::RecordingReader reader(o.recording_path, map, map_path);
  const acquisition::SourceInfo& info = reader.info();
  std::vector<Range> ranges(reader.channels().size());
  Range bit_depth, hole_depth;
  std::int64_t on_bottom = 0;
  double first_index = std::numeric_limits<double>::quiet_NaN();
  double last_index = first_index;
  acquisition::Block block;
  while (reader.Next(block)) {
    if (std::isnan(first_index) && !block.index.empty()) first_index = block.index.front();
    if (!block.index.empty()) last_index = block.index.back();
    for (std::size_t c = 0; c < ranges.size(); ++c) {
      for (const double v : block.channels[c]) ranges[c].Add(v);
    }
    for (std::size_t k = 0; k < block.bit_depth_ft.size(); ++k) {
      bit_depth.Add(block.bit_depth_ft[k]);
      hole_depth.Add(block.hole_depth_ft[k]);
      on_bottom += block.on_bottom[k] ? 1 : 0;
    }
  }
  std::cout << o.recording_path << "\n"
            << "  format:   " << info.format << "\n"
            << (info.column_names.empty() ? "  channels: " : "  columns:  ")
            << (info.column_names.empty() ? info.channels
                                          : static_cast<int>(info.column_names.size()) + 1)
            << " in the file, " << reader.channels().size() << " mapped (" << map_path << ")\n";
  if (info.depth_indexed) {
    std::cout << "  index:    depth, " << reader.samples_read() << " rows, "
              << Fixed(first_index, 2) << " to " << Fixed(last_index, 2) << " ft\n";
  } else {
    std::cout << "  rate:     " << Significant(info.sample_rate_hz) << " Hz\n"
              << "  duration: " << Fixed(reader.samples_read() / info.sample_rate_hz, 2) << " s ("
              << reader.samples_read() << " samples)\n";
  }
  for (const std::string& warning : reader.warnings())
    std::cout << "  warning:  " << warning << "\n";
  std::cout << "\n";
  TextTable table({"channel", "quantity", "unit", "min", "mean", "max", "invalid"});
  for (std::size_t c = 0; c < ranges.size(); ++c) {
    const auto& channel = reader.channels()[c];
    const Range& r = ranges[c];
    const auto& spans = reader.health()[c].spans();
    std::string invalid = spans.empty() ? "-" : std::to_string(spans.size()) + " spans";
    if (!spans.empty()) invalid += ", first " + SpanText(spans.front(), info.depth_indexed);
    table.AddRow({channel.name, std::string(acquisition::QuantityName(channel.quantity)),
                  channel.unit, r.finite ? Significant(r.low, 5) : "-",
                  r.finite ? Significant(r.sum / static_cast<double>(r.finite), 5) : "-",
                  r.finite ? Significant(r.high, 5) : "-", invalid});
  }
  table.Print(std::cout);
  if (reader.has_depth()) {
    std::cout << "\nDepth (" << acquisition::DepthSourceText(reader.depth_source());
    if (reader.depth_source() == acquisition::DepthSource::kHeadPosition) {
      std::cout << "; rod " << Significant(map.rig.rod_length_ft) << " ft, deck "
                << Significant(map.rig.deck_height_ft) << " ft, " << map.rig.initial_rods
                << " rod(s) at the start";
    }
    std::cout << ")\n"
              << "  bit depth " << Fixed(bit_depth.low, 2) << " to " << Fixed(bit_depth.high, 2)
              << " ft; hole depth " << Fixed(hole_depth.low, 2) << " to "
              << Fixed(hole_depth.high, 2) << " ft; on bottom "
              << Fixed(100.0 * static_cast<double>(on_bottom) /
                           std::max<std::int64_t>(1, reader.samples_read()),
                       1)
              << "% of samples\n";
    TextTable rods({"rod change", "from (s)", "to (s)", "hole depth (ft)", "rods after"});
    int n = 1;
    for (const auto& change : reader.rod_changes()) {
      rods.AddRow({std::to_string(n++), Fixed(change.start_s, 1), Fixed(change.end_s, 1),
                   Fixed(change.hole_depth_ft, 2), std::to_string(change.rods_after)});
    }
    if (!reader.rod_changes().empty()) {
      std::cout << "\n";
      rods.Print(std::cout);
    }
  }
}

}  // namespace

void AddInspectCommand(CLI::App& app) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* inspect = app.add_subcommand(
      "inspect",
      "Describe a recording: format, rate, channels and ranges, health, rod changes, depth. "
      "Without a channel map: every column with its unit, range and a guess at its quantity");
  inspect->add_option("FILE", o->recording_path, "Recording (sound file or text export)")
      ->required();
  inspect->add_option("--channels", o->map_path,
                      "Channel map (drillkit.channels/1); default: NAME.channels.json beside FILE, "
                      "and without one the file is surveyed");
  inspect->callback([o] { RunInspect(*o); });
}

}  // namespace drillkit::cli
