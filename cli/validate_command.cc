#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/plot.h"
#include "cli/table.h"
#include "core/cleanup.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/output_set.h"
#include "model/model_file.h"
#include "model/strata.h"
#include "pipeline/validate.h"
#include "validation/replay.h"

namespace drillkit::cli {
namespace {

struct ValidateOptions {
  std::vector<std::string> logs;
  std::string model_path;
  std::string map_path;
  std::string strata_path;
  std::string output_dir;
};

std::string Percent(const validation::ChannelFit& f) {
  return std::isfinite(f.fit_percent) ? Fixed(f.fit_percent, 1) : "-";
}

void WriteOverlayHeader(std::ostream& out) {
  out << "time_s,depth_ft,rock";
  for (const char* name : validation::kChannelNames)
    out << ",recorded_" << name << ",simulated_" << name;
  out << '\n' << std::setprecision(8);
}

void WriteOverlayRow(const validation::ReplaySample& s, std::ostream& out) {
  out << s.time_s << ',' << s.depth_ft << ',' << CsvField(s.rock_id);
  for (std::size_t c = 0; c < 4; ++c) {
    out << ',';
    if (std::isfinite(s.recorded[c])) out << s.recorded[c];
    out << ',';
    if (std::isfinite(s.simulated[c])) out << s.simulated[c];
  }
  out << '\n';
}

void PrintReplay(const std::string& log,
                 const std::string& model_path,
                 const validation::ReplaySummary& r) {
  std::cout << log << ": replayed through " << model_path << " (rotary from "
            << (r.used_speed_setpoint ? "the speed set-point" : "the measured speed")
            << ", feed from "
            << (r.used_feed_setpoint ? "the feed set-point" : "the measured feed pressure")
            << "; section 8.1)\n";
  TextTable overall({"channel", "fit %", "RMS error", "samples"});
  for (std::size_t c = 0; c < 4; ++c) {
    overall.AddRow({validation::kChannelNames[c], Percent(r.overall[c]),
                    Significant(r.overall[c].rms_error, 4), std::to_string(r.overall[c].samples)});
  }
  overall.Print(std::cout);
  TextTable rocks({"rock", "feed fit %", "rot fit %", "rpm fit %", "R fit %"});
  for (const auto& rock : r.per_rock) {
    rocks.AddRow({rock.rock, Percent(rock.channels[0]), Percent(rock.channels[1]),
                  Percent(rock.channels[2]), Percent(rock.channels[3])});
  }
  std::cout << "\n";
  rocks.Print(std::cout);
  if (!r.partings.empty()) std::cout << "\nWhere simulation and log part (largest first)\n";
  for (const auto& p : r.partings) {
    std::cout << "  " << validation::kChannelNames[p.channel] << ": " << Fixed(p.start_s, 1)
              << " to " << Fixed(p.end_s, 1) << " s, simulated less recorded up to "
              << Significant(p.peak_error, 4) << "\n";
  }
}

void RunValidate(const ValidateOptions& o) {
  const model::DrillModel model =
      ReadModelInFeedPressure(o.model_path, "validation, which runs the simulator");
  const model::Strata strata = model::ReadStrataFile(o.strata_path);
  pipeline::RequireStrataRocks(model, o.model_path, strata, o.strata_path);
  if (!o.output_dir.empty()) std::filesystem::create_directories(o.output_dir);
  for (const std::string& log : o.logs) {
    if (o.output_dir.empty()) {
      PrintReplay(log, o.model_path, pipeline::ValidateLog(log, o.map_path, model, strata));
      std::cout << "\n";
      continue;
    }
    // The overlay's rows are written as the replay makes them: a long log's are never held.
    const std::string path = (std::filesystem::path(o.output_dir) /
                              (std::filesystem::path(log).stem().string() + ".validation.csv"))
                                 .string();
    const std::string plot = path.substr(0, path.size() - 4) + ".svg";
    OutputSet outputs;
    validation::ReplaySummary r;
    outputs.Write(path, [&](std::ostream& out) {
      WriteOverlayHeader(out);
      r = pipeline::ValidateLog(
          log, o.map_path, model, strata,
          [&](const validation::ReplaySample& s) { WriteOverlayRow(s, out); });
    });
    PrintReplay(log, o.model_path, r);
    const std::string svg = ValidationOverlaySvg(TemporaryFor(path).string(),
                                                 std::filesystem::path(path).filename().string());
    outputs.Write(plot, [&](std::ostream& out) { out << svg; });
    outputs.Commit();
    std::cout << "Wrote " << path << " and " << plot << "\n\n";
  }
}

}  // namespace

void AddValidateCommand(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* validate = app.add_subcommand(
      "validate", "Replay logs through the simulator on a model and compare (section 8.1)");
  validate->add_option("LOG", o->logs, "Recordings or exports")->required();
  validate->add_option("--model", o->model_path, "Model to validate")->required();
  validate->add_option("--channels", o->map_path,
                       "Channel map for every LOG; default each sidecar");
  validate->add_option("--strata", o->strata_path, "Strata file giving the rock by depth")
      ->required();
  validate->add_option("--output-dir", o->output_dir,
                       "Folder for each log's recorded-and-simulated series and its figure "
                       "(LOG.validation.csv, .svg)");
  validate->callback([o] { RunValidate(*o); });
}

}  // namespace drillkit::cli
