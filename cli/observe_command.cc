#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/channel_map.h"
#include "cli/commands.h"
#include "cli/observe_logs.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "model/strata.h"
#include "regression/depth_intervals.h"
#include "regression/friction.h"
#include "regression/observation_table.h"
#include "regression/segmentation.h"

namespace drillkit::cli {
namespace {

struct ObserveOptions {
  std::vector<std::string> logs;
  std::string map_path;
  std::string strata_path;
  std::string model_path;
  std::string output_path;
  std::string by = "state";
  double interval_ft = 1.0;
};

void RunObserve(const ObserveOptions& o) {
  const model::Strata strata = model::ReadStrataFile(o.strata_path);
  const LoggedObservations observed =
      ObserveLogs({o.logs, o.map_path, o.model_path, o.by == "depth", o.interval_ft}, strata);
  WriteFileAtomically(o.output_path, [&](std::ostream& out) {
    regression::WriteObservationsCsv(observed.table, out);
  });
  std::cout << "Wrote " << DisplayPath(o.output_path) << "\n";
}

}  // namespace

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

void AddObservingOptions(CLI::App& command, std::string& by, double& interval_ft) {
  command
      .add_option("--by", by,
                  "state: the states of test logs; depth: depth intervals of on-bottom "
                  "samples, for production logs (depth-indexed logs always)")
      ->capture_default_str()
      ->check(CLI::IsMember({"state", "depth"}));
  command.add_option("--interval-ft", interval_ft, "Depth interval for --by depth")
      ->capture_default_str()
      ->check(Positive());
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
  AddObservingOptions(*observe, o->by, o->interval_ft);
  observe->add_option("-o,--output", o->output_path, "Observations CSV to write")->required();
  observe->callback([o] { RunObserve(*o); });
}

}  // namespace drillkit::cli
