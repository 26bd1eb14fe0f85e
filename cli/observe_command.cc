#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/channel_map.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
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

std::string MapOf(const std::string& log, const std::string& map_path) {
  return map_path.empty() ? acquisition::SidecarMapPath(log) : map_path;
}

bool IsDepthIndexed(const std::string& log, const std::string& map_path) {
  const std::string map = MapOf(log, map_path);
  return acquisition::ReadChannelMap(map).csv.index == acquisition::CsvLayout::Index::kDepth;
}

// The friction line of eq 5.9: the model's, or fitted from the in-air states of every
// time-indexed log; none (dist left empty) when neither is to be had.
std::optional<model::RotationFriction> FrictionLine(
    const std::string& model_path,
    const std::vector<regression::AnalysisSeries>& series,
    const model::Strata& strata) {
  if (!model_path.empty()) {
    const model::RotationFriction line = model::ReadModelFile(model_path).rotation_friction;
    std::cout << "Friction line from " << model_path
              << ": P_rot = " << Significant(line.offset_psi, 5) << " + "
              << Significant(line.per_rpm_psi, 5) << " N psi\n";
    return line;
  }
  std::vector<regression::Observation> in_air;
  for (const regression::AnalysisSeries& s : series) {
    const regression::SegmentationReport report = regression::FindAirStates(s);
    for (const auto& o : regression::Observe(s, report.states, strata)) in_air.push_back(o);
  }
  try {
    const regression::FrictionFit fit = regression::FitFrictionLine(in_air);
    std::cout << "Friction line fitted to " << in_air.size()
              << " states with the bit turning in air: P_rot = "
              << Significant(fit.line.offset_psi, 5) << " (+- " << Significant(fit.offset_se_psi, 2)
              << ") + " << Significant(fit.line.per_rpm_psi, 5) << " (+- "
              << Significant(fit.per_rpm_se_psi, 2) << ") N psi, R^2 " << Fixed(*fit.line.fit.r2, 4)
              << "\n";
    return fit.line;
  } catch (const NoResultError& e) {
    std::cout << "No friction line (" << e.what()
              << "; give --model for one): dist_psi left empty\n";
    return std::nullopt;
  }
}

void RunObserve(const ObserveOptions& o) {
  const model::Strata strata = model::ReadStrataFile(o.strata_path);
  const regression::DepthIntervalSettings intervals{o.interval_ft, 1};
  // Time-indexed logs through the signal chain first: the friction line may come from all
  // of them.
  std::vector<regression::AnalysisSeries> series;
  std::vector<bool> depth_indexed;
  for (const std::string& log : o.logs) {
    depth_indexed.push_back(IsDepthIndexed(log, o.map_path));
    if (!depth_indexed.back()) {
      series.push_back(regression::DeriveSeriesOfFile(log, o.map_path));
    }
  }
  const std::optional<model::RotationFriction> friction =
      series.empty() && o.model_path.empty() ? std::nullopt
                                             : FrictionLine(o.model_path, series, strata);
  regression::ObservationTable table;
  std::optional<regression::ObservedQuantities> quantities;
  const auto add = [&](const std::string& log, std::vector<regression::Observation> rows) {
    for (auto& row : rows) {
      table.logs.push_back(std::filesystem::path(log).filename().string());
      table.rows.push_back(std::move(row));
    }
    return table.rows.size();
  };
  std::size_t next_series = 0;
  for (std::size_t i = 0; i < o.logs.size(); ++i) {
    const std::string& log = o.logs[i];
    regression::ObservedQuantities these;
    if (depth_indexed[i]) {
      regression::DepthLogObservations d = regression::ObserveDepthIndexedLog(
          log, MapOf(log, o.map_path), strata, intervals, friction);
      these = d.quantities;
      const std::size_t count = d.observations.size();
      add(log, std::move(d.observations));
      std::cout << log << ": " << count << " depth intervals of " << Significant(o.interval_ft)
                << " ft (a depth-indexed log)\n";
    } else {
      regression::AnalysisSeries& s = series[next_series++];
      if (friction) regression::ApplyFriction(s, *friction);
      if (o.by == "depth") {
        std::vector<regression::Observation> rows =
            regression::ObserveByDepth(s, strata, intervals);
        const std::size_t count = rows.size();
        add(log, std::move(rows));
        std::cout << log << ": " << count << " depth intervals of " << Significant(o.interval_ft)
                  << " ft (on-bottom samples)\n";
      } else {
        const regression::SegmentationReport report = regression::FindStates(s);
        add(log, regression::Observe(s, report.states, strata));
        std::cout << log << ": " << report.states.size() << " states (from "
                  << (report.used_speed_setpoint ? "the speed set-point" : "the measured speed")
                  << " and "
                  << (report.used_feed_setpoint ? "the feed set-point" : "the measured feed")
                  << ")\n";
      }
    }
    if (quantities && !(*quantities == these)) {
      throw InputError(log, "channels",
                       "expected the same W and rotation quantities as the logs before it "
                       "(one table holds one kind of W)");
    }
    quantities = these;
  }
  table.quantities = *quantities;
  WriteFileAtomically(o.output_path,
                      [&](std::ostream& out) { regression::WriteObservationsCsv(table, out); });
  std::cout << "Wrote " << o.output_path << "\n";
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
  observe
      ->add_option("--by", o->by,
                   "state: the states of test logs; depth: depth intervals of on-bottom "
                   "samples, for production logs (depth-indexed logs always)")
      ->capture_default_str()
      ->check(CLI::IsMember({"state", "depth"}));
  observe->add_option("--interval-ft", o->interval_ft, "Depth interval for --by depth")
      ->capture_default_str()
      ->check(Positive());
  observe->add_option("-o,--output", o->output_path, "Observations CSV to write")->required();
  observe->callback([o] { RunObserve(*o); });
}

}  // namespace drillkit::cli
