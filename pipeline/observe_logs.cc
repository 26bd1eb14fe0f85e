#include "pipeline/observe_logs.h"

#include <cmath>
#include <filesystem>
#include <memory>

#include "acquisition/channel_map.h"
#include "acquisition/recording.h"
#include "acquisition/sources.h"
#include "core/error.h"
#include "core/number_format.h"
#include "core/standard_io.h"
#include "identification/dynamics_series.h"
#include "regression/analysis_series.h"
#include "regression/depth_intervals.h"
#include "regression/segmentation.h"

namespace drillkit::pipeline {
namespace {

// A log with its channel map, resolved and read once, and the reader open on it; a
// time-indexed log, once read, with its states or intervals observed, their dist waiting for
// the friction line.
struct Log {
  std::string path;
  std::string map_file;
  std::unique_ptr<acquisition::RecordingReader> reader;
  bool depth_indexed = false;
  std::unique_ptr<regression::LogObserver> observer;
  std::vector<std::string> warnings;  // the reader's
  acquisition::DepthSource depth_source = acquisition::DepthSource::kNone;
};

// A text export's map says how it is indexed; a LAS file says so itself (its index curve's
// unit), whatever a map drafted from it holds in its csv section: the reader knows either way.
Log OpenLog(const std::string& path, const std::string& map_path) {
  Log log;
  log.path = path;
  log.map_file = acquisition::ResolveChannelMap(path, map_path);
  const acquisition::ChannelMap map = acquisition::ReadChannelMap(log.map_file);
  using acquisition::Quantity;
  if (acquisition::IsLas(path)) {
    // Its stage, once the index is known, requires the channels it needs.
    log.reader = std::make_unique<acquisition::RecordingReader>(path, map, log.map_file,
                                                                std::vector<Quantity>{}, "observe");
  } else if (map.csv.index == acquisition::CsvLayout::Index::kDepth) {
    log.reader = std::make_unique<acquisition::RecordingReader>(
        path, map, log.map_file,
        std::vector<Quantity>{Quantity::kRotarySpeed, Quantity::kPenetrationRate},
        "observations by depth");
  } else {
    log.reader = regression::OpenSeriesReader(path, map, log.map_file);
  }
  log.depth_indexed = log.reader->info().depth_indexed;
  return log;
}

// The series observations read: of the other channels, only the set-points (the states' steps)
// and what an observation averages (regression::SeriesSampler).
regression::SeriesSettings ObservedSeries() {
  using acquisition::Quantity;
  regression::SeriesSettings settings;
  settings.others = {Quantity::kFeedSetpoint,          Quantity::kRotarySpeedSetpoint,
                     Quantity::kVibrationAxial,        Quantity::kVibrationTransverse,
                     Quantity::kVibrationLongitudinal, Quantity::kBailingAirPressure};
  return settings;
}

std::string LineText(const model::RotationFriction& line) {
  return "P_rot = " + Significant(line.offset_psi, 5) + " + " + Significant(line.per_rpm_psi, 5) +
         " N psi";
}

// The friction line of eq 5.9: the request's, or fitted from the in-air states of every
// time-indexed log, or else the fallback; none (dist left empty) when none is to be had.
std::optional<model::RotationFriction> FrictionLine(const ObserveRequest& r,
                                                    const std::vector<Log>& logs,
                                                    const model::Strata& strata,
                                                    ObservedLogs& out) {
  if (r.friction) {
    out.messages.push_back("Friction line from " + r.friction->source + ": " +
                           LineText(r.friction->line));
    return r.friction->line;
  }
  std::vector<regression::Observation> in_air;
  bool timed = false;
  for (const Log& log : logs) {
    if (!log.observer) continue;
    timed = true;
    for (auto& o : log.observer->AirObservations(strata)) in_air.push_back(std::move(o));
  }
  try {
    if (!timed) throw NoResultError("no time-indexed log, so no state in air");
    const regression::FrictionFit fit = regression::FitFrictionLine(in_air);
    out.friction_fit = fit;
    out.messages.push_back(
        "Friction line fitted to " + std::to_string(in_air.size()) +
        " states with the bit turning in air: P_rot = " + Significant(fit.line.offset_psi, 5) +
        " (+- " + Significant(fit.offset_se_psi, 2) + ") + " +
        Significant(fit.line.per_rpm_psi, 5) + " (+- " + Significant(fit.per_rpm_se_psi, 2) +
        ") N psi, R^2 " + Fixed(*fit.line.fit.r2, 4));
    return fit.line;
  } catch (const NoResultError& e) {
    if (r.fallback_friction) {
      out.messages.push_back("Friction line from " + r.fallback_friction->source +
                             " (none fitted from the logs: " + e.what() +
                             "): " + LineText(r.fallback_friction->line));
      return r.fallback_friction->line;
    }
    out.messages.push_back(std::string("No friction line (") + e.what() +
                           "; give --model for one): dist_psi left empty");
    return std::nullopt;
  }
}

// What the reader took in a way the user should know (a LAS file's excess curves, run-on
// values), so that no value is changed in silence.
void AddWarnings(const std::string& log,
                 const std::vector<std::string>& warnings,
                 std::vector<std::string>& messages) {
  for (const std::string& warning : warnings) {
    messages.push_back(DisplayPath(log) + ": warning: " + warning);
  }
}

}  // namespace

void ObservingSettings::Validate(const std::string& where) const {
  if (!(std::isfinite(interval_ft) && interval_ft > 0.0)) {
    throw InputError(where, "interval", "expected a positive length, not " + interval_text);
  }
}

ObservedLogs ObserveLogs(const ObserveRequest& r, const model::Strata& strata) {
  r.observing.Validate("observe");
  const regression::DepthIntervalSettings intervals{r.observing.interval_ft, 1};
  // Time-indexed logs through the signal chain first, each read once and closed, its
  // observations made as its series streams: the friction line may come from all of them,
  // so their dist waits for it. Depth-indexed logs stay open until then.
  std::vector<Log> logs;
  ObservedLogs out;
  bool timed = false;
  for (const std::string& path : r.logs) {
    Log log = OpenLog(path, r.map_path);
    if (!log.depth_indexed) {
      timed = true;
      std::optional<identification::DynamicsSeriesBuilder> dynamics;
      LogDynamics made{log.path, std::nullopt, ""};
      if (r.dynamics) {
        try {
          dynamics.emplace(*log.reader, log.map_file);
        } catch (const InputError& e) {
          made.none = e.what();
        }
      }
      log.observer = std::make_unique<regression::LogObserver>(
          r.observing.by_depth ? std::optional(intervals) : std::nullopt);
      log.depth_source = log.reader->depth_source();
      log.warnings = regression::StreamSeries(*log.reader, log.map_file, ObservedSeries(),
                                              *log.observer, [&](const acquisition::Block& block) {
                                                if (dynamics) dynamics->Add(block);
                                              });
      log.observer->End();
      log.reader.reset();
      if (dynamics) made.series = dynamics->Finish();
      if (r.dynamics) out.dynamics.push_back(std::move(made));
    }
    logs.push_back(std::move(log));
  }
  if (timed || r.friction || r.fallback_friction) {
    out.friction = FrictionLine(r, logs, strata, out);
  }
  regression::ObservationTable& table = out.table;
  std::optional<regression::ObservedQuantities> quantities;
  const auto add = [&](const std::string& log, std::vector<regression::Observation> rows) {
    const std::size_t count = rows.size();
    for (auto& row : rows) {
      table.logs.push_back(std::filesystem::path(log).filename().string());
      table.rows.push_back(std::move(row));
    }
    return count;
  };
  for (const Log& log : logs) {
    regression::ObservedQuantities these;
    if (log.depth_indexed) {
      regression::DepthLogObservations d = regression::ObserveDepthIndexedLog(
          *log.reader, log.map_file, strata, intervals, out.friction);
      these = d.quantities;
      AddWarnings(log.path, d.warnings, out.messages);
      if (d.hydraulics) {
        if (out.hydraulics &&
            (out.hydraulics->feed_area_in2 != d.hydraulics->feed_area_in2 ||
             out.hydraulics->torque_ft_lbf_per_psi != d.hydraulics->torque_ft_lbf_per_psi)) {
          throw InputError(log.map_file, "rig.hydraulics",
                           "expected the same hydraulics as the maps of the logs before it");
        }
        out.hydraulics = d.hydraulics;
      }
      const std::size_t count = add(log.path, std::move(d.observations));
      out.messages.push_back(log.path + ": " + std::to_string(count) + " depth intervals of " +
                             r.observing.interval_text + " (a depth-indexed log)");
    } else {
      AddWarnings(log.path, log.warnings, out.messages);
      const std::size_t count = add(log.path, log.observer->Observations(strata, out.friction));
      if (r.observing.by_depth) {
        out.messages.push_back(log.path + ": " + std::to_string(count) + " depth intervals of " +
                               r.observing.interval_text + " (on-bottom samples, " +
                               DepthSourceText(log.depth_source) + ")");
      } else {
        const regression::SegmentationReport& report = log.observer->states();
        out.messages.push_back(
            log.path + ": " + std::to_string(report.states.size()) + " states (from " +
            (report.used_speed_setpoint ? "the speed set-point" : "the measured speed") + " and " +
            (report.used_feed_setpoint ? "the feed set-point" : "the measured feed") + ")");
      }
    }
    if (quantities && !(*quantities == these)) {
      throw InputError(log.path, "channels",
                       "expected the same W and rotation quantities as the logs before it "
                       "(one table holds one kind of W)");
    }
    quantities = these;
  }
  table.quantities = quantities.value_or(regression::ObservedQuantities{});
  return out;
}

}  // namespace drillkit::pipeline
