#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "acquisition/survey.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"
#include "pipeline/inspect.h"

namespace drillkit::cli {
namespace {

struct InspectOptions {
  std::string recording_path;
  std::string map_path;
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
  const pipeline::RecordingSummary summary =
      pipeline::SummarizeRecording(o.recording_path, o.map_path);
  const acquisition::SourceInfo& info = summary.info;
  std::cout << o.recording_path << "\n"
            << "  format:   " << info.format << "\n"
            << (info.column_names.empty() ? "  channels: " : "  columns:  ")
            << (info.column_names.empty() ? info.channels
                                          : static_cast<int>(info.column_names.size()) + 1)
            << " in the file, " << summary.channels.size() << " mapped (" << summary.map_file
            << ")\n";
  if (info.depth_indexed) {
    std::cout << "  index:    depth, " << summary.samples << " rows, "
              << Fixed(summary.first_index, 2) << " to " << Fixed(summary.last_index, 2) << " ft\n";
  } else {
    std::cout << "  rate:     " << Significant(info.sample_rate_hz) << " Hz\n"
              << "  duration: " << Fixed(summary.samples / info.sample_rate_hz, 2) << " s ("
              << summary.samples << " samples)\n";
  }
  for (const std::string& warning : summary.warnings)
    std::cout << "  warning:  " << warning << "\n";
  std::cout << "\n";
  TextTable table({"channel", "quantity", "unit", "min", "mean", "max", "invalid"});
  for (const pipeline::ChannelSummary& c : summary.channels) {
    const acquisition::OutputChannel& channel = c.channel;
    const pipeline::ValueRange& r = c.range;
    const auto& spans = c.invalid;
    std::string invalid = spans.empty() ? "-" : std::to_string(spans.size()) + " spans";
    if (!spans.empty()) invalid += ", first " + SpanText(spans.front(), info.depth_indexed);
    table.AddRow({channel.name, std::string(acquisition::QuantityName(channel.quantity)),
                  channel.unit, r.finite ? Significant(r.low, 5) : "-",
                  r.finite ? Significant(r.Mean(), 5) : "-",
                  r.finite ? Significant(r.high, 5) : "-", invalid});
  }
  table.Print(std::cout);
  if (summary.depth_source != acquisition::DepthSource::kNone) {
    std::cout << "\nDepth (" << acquisition::DepthSourceText(summary.depth_source);
    if (summary.depth_source == acquisition::DepthSource::kHeadPosition) {
      std::cout << "; rod " << Significant(summary.rig.rod_length_ft) << " ft, deck "
                << Significant(summary.rig.deck_height_ft) << " ft, " << summary.rig.initial_rods
                << " rod(s) at the start";
    }
    std::cout << ")\n"
              << "  bit depth " << Fixed(summary.bit_depth_ft.low, 2) << " to "
              << Fixed(summary.bit_depth_ft.high, 2) << " ft; hole depth "
              << Fixed(summary.hole_depth_ft.low, 2) << " to "
              << Fixed(summary.hole_depth_ft.high, 2) << " ft; on bottom "
              << Fixed(100.0 * static_cast<double>(summary.on_bottom_samples) /
                           std::max<std::int64_t>(1, summary.samples),
                       1)
              << "% of samples\n";
    TextTable rods({"rod change", "from (s)", "to (s)", "hole depth (ft)", "rods after"});
    int n = 1;
    for (const auto& change : summary.rod_changes) {
      rods.AddRow({std::to_string(n++), Fixed(change.start_s, 1), Fixed(change.end_s, 1),
                   Fixed(change.hole_depth_ft, 2), std::to_string(change.rods_after)});
    }
    if (!summary.rod_changes.empty()) {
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
