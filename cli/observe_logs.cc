#include "cli/observe_logs.h"

#include <filesystem>
#include <iostream>

#include "acquisition/channel_map.h"
#include "acquisition/sources.h"
#include "cli/table.h"
#include "core/error.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "regression/depth_intervals.h"
#include "regression/segmentation.h"

namespace drillkit::cli {
namespace {

std::string MapOf(const std::string& log, const std::string& map_path) {
  return acquisition::ResolveChannelMap(log, map_path);
}

// A text export's map says how it is indexed; a LAS file says so itself (its index curve's
// unit), whatever a map drafted from it holds in its csv section.
bool IsDepthIndexed(const std::string& log, const std::string& map_path) {
  const acquisition::ChannelMap map = acquisition::ReadChannelMap(MapOf(log, map_path));
  if (acquisition::IsLas(log)) return acquisition::OpenRecording(log, map)->info().depth_indexed;
  return map.csv.index == acquisition::CsvLayout::Index::kDepth;
}

model::RotationFriction ModelFrictionLine(const std::string& model_path, const std::string& why) {
  const model::RotationFriction line = model::ReadModelFile(model_path).rotation_friction;
  std::cout << "Friction line from " << model_path << why
            << ": P_rot = " << Significant(line.offset_psi, 5) << " + "
            << Significant(line.per_rpm_psi, 5) << " N psi\n";
  return line;
}

// The friction line of eq 5.9: the model's, or fitted from the in-air states of every
// time-indexed log, or else the fallback model's; none (dist left empty) when none is to be
// had.
std::optional<model::RotationFriction> FrictionLine(
    const LogObservationRequest& r,
    const std::vector<regression::AnalysisSeries>& series,
    const model::Strata& strata,
    std::optional<regression::FrictionFit>& fitted) {
  if (!r.friction_model_path.empty()) return ModelFrictionLine(r.friction_model_path, "");
  std::vector<regression::Observation> in_air;
  for (const regression::AnalysisSeries& s : series) {
    const regression::SegmentationReport report = regression::FindAirStates(s);
    for (const auto& o : regression::Observe(s, report.states, strata)) in_air.push_back(o);
  }
  try {
    if (series.empty()) throw NoResultError("no time-indexed log, so no state in air");
    const regression::FrictionFit fit = regression::FitFrictionLine(in_air);
    fitted = fit;
    std::cout << "Friction line fitted to " << in_air.size()
              << " states with the bit turning in air: P_rot = "
              << Significant(fit.line.offset_psi, 5) << " (+- " << Significant(fit.offset_se_psi, 2)
              << ") + " << Significant(fit.line.per_rpm_psi, 5) << " (+- "
              << Significant(fit.per_rpm_se_psi, 2) << ") N psi, R^2 " << Fixed(*fit.line.fit.r2, 4)
              << "\n";
    return fit.line;
  } catch (const NoResultError& e) {
    if (!r.fallback_friction_model_path.empty()) {
      return ModelFrictionLine(r.fallback_friction_model_path,
                               std::string(" (none fitted from the logs: ") + e.what() + ")");
    }
    std::cout << "No friction line (" << e.what()
              << "; give --model for one): dist_psi left empty\n";
    return std::nullopt;
  }
}

// What the reader took in a way the user should know (a LAS file's excess curves, run-on
// values), so that no value is changed in silence.
void PrintWarnings(const std::string& log, const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings) {
    std::cout << DisplayPath(log) << ": warning: " << warning << "\n";
  }
}

}  // namespace

LoggedObservations ObserveLogs(const LogObservationRequest& r, const model::Strata& strata) {
  const regression::DepthIntervalSettings intervals{r.observing.interval_ft, 1};
  // Time-indexed logs through the signal chain first: the friction line may come from all
  // of them.
  std::vector<regression::AnalysisSeries> series;
  std::vector<bool> depth_indexed;
  for (const std::string& log : r.logs) {
    depth_indexed.push_back(IsDepthIndexed(log, r.map_path));
    if (!depth_indexed.back()) {
      series.push_back(regression::DeriveSeriesOfFile(log, r.map_path));
    }
  }
  LoggedObservations out;
  if (!series.empty() || !r.friction_model_path.empty() ||
      !r.fallback_friction_model_path.empty()) {
    out.friction = FrictionLine(r, series, strata, out.friction_fit);
  }
  const std::optional<model::RotationFriction>& friction = out.friction;
  regression::ObservationTable& table = out.table;
  std::optional<regression::ObservedQuantities> quantities;
  const auto add = [&](const std::string& log, std::vector<regression::Observation> rows) {
    for (auto& row : rows) {
      table.logs.push_back(std::filesystem::path(log).filename().string());
      table.rows.push_back(std::move(row));
    }
    return table.rows.size();
  };
  std::size_t next_series = 0;
  for (std::size_t i = 0; i < r.logs.size(); ++i) {
    const std::string& log = r.logs[i];
    regression::ObservedQuantities these;
    if (depth_indexed[i]) {
      regression::DepthLogObservations d = regression::ObserveDepthIndexedLog(
          log, MapOf(log, r.map_path), strata, intervals, friction);
      these = d.quantities;
      PrintWarnings(log, d.warnings);
      if (d.hydraulics) {
        if (out.hydraulics &&
            (out.hydraulics->feed_area_in2 != d.hydraulics->feed_area_in2 ||
             out.hydraulics->torque_ft_lbf_per_psi != d.hydraulics->torque_ft_lbf_per_psi)) {
          throw InputError(MapOf(log, r.map_path), "rig.hydraulics",
                           "expected the same hydraulics as the maps of the logs before it");
        }
        out.hydraulics = d.hydraulics;
      }
      const std::size_t count = d.observations.size();
      add(log, std::move(d.observations));
      std::cout << log << ": " << count << " depth intervals of " << r.observing.interval_text
                << " (a depth-indexed log)\n";
    } else {
      regression::AnalysisSeries& s = series[next_series++];
      PrintWarnings(log, s.warnings);
      if (friction) regression::ApplyFriction(s, *friction);
      if (r.observing.by_depth) {
        std::vector<regression::Observation> rows =
            regression::ObserveByDepth(s, strata, intervals);
        const std::size_t count = rows.size();
        add(log, std::move(rows));
        std::cout << log << ": " << count << " depth intervals of " << r.observing.interval_text
                  << " (on-bottom samples, " << DepthSourceText(s.depth_source) << ")\n";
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
  table.quantities = quantities.value_or(regression::ObservedQuantities{});
  return out;
}

}  // namespace drillkit::cli
