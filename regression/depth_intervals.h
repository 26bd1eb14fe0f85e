#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/depth.h"
#include "model/drill_model.h"
#include "model/strata.h"
#include "regression/analysis_series.h"
#include "regression/observation.h"

namespace drillkit::regression {

// Production logs have no test protocol: the operator drills and W and N wander. Their
// on-bottom samples are averaged per depth interval [k interval, (k + 1) interval) instead
// of per state, so a fleet's normal holes feed the same fits.
struct DepthIntervalSettings {
  double interval_ft = 1.0;
  int min_samples = 1;  // an interval with fewer samples is left out
  // In a time-indexed log, samples with the bit turning slower than this are not drilling
  // (a bit resting on bottom between runs, a penetration test) and are left out of the
  // averages; the fits' own screen on N is the same.
  double min_rpm = acquisition::kMinDrillingRpm;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// The intervals' averages as their samples come, so that a log need not be held: keyed by
// interval number, each with its first and last time.
class DepthIntervals {
 public:
  // Throws drillkit::Error for an interval not positive.
  explicit DepthIntervals(const DepthIntervalSettings& settings);
  // A time-indexed series row, sampled: counted where it is on bottom below the collar with a
  // known depth and the bit turning at least min_rpm, at its unfiltered hole depth (the depth
  // FIR's smoothing, 16 s each side at 1 Hz, would move it into its neighbours where the bit
  // runs fast).
  void AddRow(const SeriesRow& row, ObservationSample sample);
  // A depth-indexed log's sample at its index depth (no time).
  void AddAtDepth(double depth_ft, const ObservationSample& sample);
  // Each interval with min_samples or more, shallowest first, dist from `friction`.
  std::vector<Observation> Finish(const model::Strata& strata,
                                  const std::optional<model::RotationFriction>& friction) const;

 private:
  struct Interval {
    ObservationAccumulator accumulator;
    double first_s, last_s;
  };
  Interval& At(double depth_ft);

  DepthIntervalSettings settings_;
  std::map<long, Interval> intervals_;
};

// From a time-indexed analysis series: its rows through DepthIntervals::AddRow. Each
// observation's state has stepped "depth", start_s / end_s the first and last time in the
// interval; dist from `friction`. Throws drillkit::Error for an interval not positive.
std::vector<Observation> ObserveByDepth(
    const AnalysisSeries& series,
    const model::Strata& strata,
    const DepthIntervalSettings& settings = {},
    const std::optional<model::RotationFriction>& friction = {});

struct DepthLogObservations {
  ObservedQuantities quantities;
  std::vector<Observation> observations;
  std::vector<std::string> warnings;            // the reader's, for the user
  std::optional<model::Hydraulics> hydraulics;  // the map's rig hydraulics, where it gives them
};

// From a depth-indexed log (LAS, a depth CSV): its rows averaged per interval of the index
// depth, start_s / end_s NaN (no time). Needs rotary speed, penetration rate, and W as feed
// pressure or weight on bit; the rotation load is rotation pressure or torque where mapped,
// a torque read as rotation pressure through the map's rig.hydraulics (K_p, eq 4.12) where
// it has them. `friction` (psi) gives dist where the load is in psi. Throws
// drillkit::InputError naming the map when a needed channel is missing, and when the log
// is time-indexed.
// The same from a reader already open on the log (`map_path` its map, for messages), so that
// a caller that opened it to learn its index does not read it twice.
DepthLogObservations ObserveDepthIndexedLog(
    acquisition::RecordingReader& reader,
    const std::string& map_path,
    const model::Strata& strata,
    const DepthIntervalSettings& settings = {},
    const std::optional<model::RotationFriction>& friction = {});

DepthLogObservations ObserveDepthIndexedLog(
    const std::string& log_path,
    const std::string& map_path,
    const model::Strata& strata,
    const DepthIntervalSettings& settings = {},
    const std::optional<model::RotationFriction>& friction = {});

}  // namespace drillkit::regression
