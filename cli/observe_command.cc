#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/quantity.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "model/strata.h"
#include "pipeline/observe_logs.h"
#include "regression/observation_table.h"

namespace drillkit::cli {
namespace {

struct ObserveOptions {
  std::vector<std::string> logs;
  std::string map_path;
  std::string strata_path;
  std::string model_path;
  std::string output_path;
  pipeline::ObservingSettings observing;
  UnitSystem units = UnitSystem::kDrillkit;
};

void RunObserve(const ObserveOptions& o) {
  const model::Strata strata = model::ReadStrataFile(o.strata_path);
  const pipeline::ObservedLogs observed = pipeline::ObserveLogs(
      {o.logs, o.map_path, o.observing, FrictionOfModel(o.model_path), {}}, strata);
  PrintMessages(observed.messages);
  WriteFileAtomically(o.output_path, [&](std::ostream& out) {
    WriteCsvIn(o.units, out,
               [&](std::ostream& csv) { regression::WriteObservationsCsv(observed.table, csv); });
  });
  std::cout << "Wrote " << DisplayPath(o.output_path) << "\n";
}

}  // namespace

void PrintMessages(const std::vector<std::string>& messages) {
  for (const std::string& message : messages) std::cout << message << "\n";
}

std::optional<pipeline::KnownFriction> FrictionOfModel(const std::string& path) {
  if (path.empty()) return std::nullopt;
  return pipeline::KnownFriction{model::ReadModelFile(path).rotation_friction, path};
}

CLI::Validator Positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v) && v > 0.0) return "";
        } catch (const std::exception&) {
        }
        return "expected a positive number, not " + text;
      },
      "POSITIVE");
}

// "0.25 m", "0.25m", "3" (ft): a depth interval in any length unit drillkit converts.
std::string ParseInterval(const std::vector<std::string>& tokens,
                          pipeline::ObservingSettings& choice) {
  std::string text = tokens.front();
  std::string unit = tokens.size() > 1 ? tokens[1] : "";
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return "expected a positive length such as 0.25 m or 1 ft, not " + text;
  }
  if (unit.empty())
    unit = text.substr(used);
  else if (used != text.size())
    return "expected a number before the unit, not " + text;
  if (unit.empty()) unit = "ft";
  const auto to_ft = acquisition::ConversionToInternal(acquisition::Quantity::kHoleDepth, unit);
  if (!to_ft) {
    return "expected a length unit (" +
           acquisition::AcceptedUnitList(acquisition::Quantity::kHoleDepth) + "), not " + unit;
  }
  if (!std::isfinite(value) || !(value > 0.0)) {
    return "expected a positive length, not " + tokens.front();
  }
  choice.interval_ft = value * to_ft->factor;
  choice.interval_text = Significant(value) + " " + unit;
  return "";
}

void AddObservingOptions(CLI::App& command, pipeline::ObservingSettings& choice) {
  command
      .add_option_function<std::string>(
          "--by", [&choice](const std::string& by) { choice.by_depth = by == "depth"; },
          "state: the states of test logs; depth: depth intervals of on-bottom "
          "samples, for production logs (depth-indexed logs always)")
      ->default_str("state")
      ->check(CLI::IsMember({"state", "depth"}));
  CLI::Option* interval =
      command
          .add_option_function<std::vector<std::string>>(
              "--interval",
              [&choice](const std::vector<std::string>& tokens) {
                const std::string problem = ParseInterval(tokens, choice);
                if (!problem.empty()) throw CLI::ValidationError("--interval", problem);
              },
              "Depth interval for --by depth, a length and its unit (0.25 m; ft when none)")
          ->expected(1, 2)
          ->default_str("1 ft");
  command
      .add_option_function<double>(
          "--interval-ft",
          [&choice](double interval_ft) {
            choice.interval_ft = interval_ft;
            choice.interval_text = Significant(interval_ft) + " ft";
          },
          "Depth interval for --by depth in ft (the same as --interval N ft)")
      ->check(Positive())
      ->excludes(interval);
}

void AddUnitsOption(CLI::App& command, UnitSystem& units) {
  command
      .add_option_function<std::string>(
          "--units", [&units](const std::string& name) { units = *UnitSystemFromName(name); },
          "Units of the CSV written: drillkit (psi, ft, ft/hr, in/rev, klbf, ft-lbf) or si "
          "(kPa, m, m/hr, mm/rev, kN, kN-m); columns are named with theirs")
      ->default_str("drillkit")
      ->check(CLI::IsMember({"drillkit", "si"}));
}

void AddObserveCommand(CLI::App& app) {
  auto o = std::make_shared<ObserveOptions>();
  CLI::App* observe = app.add_subcommand(
      "observe",
      "Average logs into observations: 30 s test states (section 5.1) or depth intervals");
  observe->add_option("LOG", o->logs, "Recordings, exports or depth-indexed logs")->required();
  observe->add_option("--channels", o->map_path,
                      "Channel map for every LOG; default each one's sidecar");
  observe->add_option("--strata", o->strata_path, "Strata file giving the rock by depth")
      ->required();
  observe->add_option("--model", o->model_path,
                      "Model whose friction line gives P_dist (eq 5.9); default: fitted from the "
                      "logs' states with the bit turning in air");
  AddObservingOptions(*observe, o->observing);
  observe->add_option("-o,--output", o->output_path, "Observations CSV to write")->required();
  AddUnitsOption(*observe, o->units);
  observe->callback([o] { RunObserve(*o); });
}

}  // namespace drillkit::cli
