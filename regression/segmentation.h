#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "acquisition/depth.h"
#include "model/strata.h"
#include "regression/analysis_series.h"
#include "regression/depth_intervals.h"
#include "regression/observation.h"

namespace drillkit::regression {

// How the states of a test are found in the 10 Hz series (section 5.1).
struct SegmentationSettings {
  // States hold for about 30 s (section 5.1): a plateau outside [min, max] is a transition or
  // normal drilling between tests, not a state.
  double min_state_s = 25.0;
  double max_state_s = 35.0;
  double transient_s = 5.0;  // the first 5 s of a state are transient (section 5.1)
  double tail_s = 2.0;       // the delay-compensated depth FIR looks 1.6 s ahead
  // A step: the set-point (or, without one, the measured value's 1 s mean) moves this far
  // from the current plateau's level.
  double feed_step_psi = 100.0;
  double speed_step_rpm = 5.0;
  // States with the bit turning in air, for the friction line (eqs 4.18, 5.9): the rotary
  // set-point held at least this long, at this speed or more; the first seconds (the rotary
  // actuator's response: eq 6.2's wn 4.7 rad/s, zeta 0.65 settle to 2 % in 4 / (zeta wn) =
  // 1.3 s after the 0.2 s delay) and the last (a measured step is found a little late) left
  // out.
  double air_min_state_s = 5.0;
  double air_min_rpm = acquisition::kMinDrillingRpm;
  double air_transient_s = 2.0;
  double air_tail_s = 0.5;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// What the detector decided and why, for the user to check (one line each).
struct SegmentationReport {
  std::vector<State> states;
  std::vector<std::string> decisions;
  bool used_feed_setpoint = false;
  bool used_speed_setpoint = false;
};

// Finds states in `series`: plateaus of the set-point channels where the series has them
// (named rotary_speed_setpoint / feed_setpoint among its other channels), of the measured W
// and N otherwise, ended by steps and by the bit leaving the bottom. LogObserver's states,
// over the series' rows.
SegmentationReport FindStates(const AnalysisSeries& series,
                              const SegmentationSettings& settings = {});

// Finds the states with the bit off bottom and turning, whose rotation pressure is friction
// alone (eq 4.18): plateaus of the speed level between steps. Their observations (Observe)
// give the friction line (regression/friction.h).
SegmentationReport FindAirStates(const AnalysisSeries& series,
                                 const SegmentationSettings& settings = {});

// Each state's steady window of `series` averaged into one observation, dist from `friction`
// (eq 5.9; NaN without one).
std::vector<Observation> Observe(const AnalysisSeries& series,
                                 const std::vector<State>& states,
                                 const model::Strata& strata,
                                 const std::optional<model::RotationFriction>& friction = {});

// A log's states and observations as its series streams (a SeriesConsumer), whatever its
// length, holding about two minutes of rows: the in-air states always (for the friction
// line), and the test states or, by depth, the depth intervals. Each observation averages
// its samples as they pass; its dist waits for the friction line (Observations), which may
// come from every log's in-air states. A plateau's start is found by looking back from the
// step that ends it to where the value left its level: at most 100 s back, which a real
// step never reaches (it holds from 2 s before the detection).
class LogObserver final : public SeriesConsumer {
 public:
  // `by_depth`: the depth intervals instead of the test states.
  explicit LogObserver(std::optional<DepthIntervalSettings> by_depth = std::nullopt,
                       const SegmentationSettings& settings = {});
  ~LogObserver() override;
  LogObserver(const LogObserver&) = delete;
  LogObserver& operator=(const LogObserver&) = delete;

  void Begin(const SeriesLayout& layout) override;
  void Take(std::span<const SeriesRow> rows, std::span<const double> others) override;
  // After the last row: the end of the record closes the open plateaus, and the states are
  // decided.
  void End();

  const SegmentationReport& states() const;      // FindStates's (none by depth)
  const SegmentationReport& air_states() const;  // FindAirStates's
  // The in-air states' observations, which give the friction line: no dist yet.
  std::vector<Observation> AirObservations(const model::Strata& strata) const;
  // The test states' (or the depth intervals') observations, dist from `friction`.
  std::vector<Observation> Observations(
      const model::Strata& strata, const std::optional<model::RotationFriction>& friction) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drillkit::regression
