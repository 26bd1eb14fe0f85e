#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "regression/observation.h"

namespace drillkit::regression {

// Tracking a rock's K across a bit's holes (docs/recognition.md, "Tracking K"): each hole's
// ln K with the model's exponents held, a Kalman filter on its level, and a CUSUM on the
// filter's standardised innovations that alarms when K keeps falling (bit wear).
struct TrackSettings {
  // The level's random walk from one hole to the next, in ln units: how fast a bit's K may
  // wander without wear.
  double process_sd_ln = 0.002;
  // How far one hole's ln K scatters about the bit's level beyond its own standard error:
  // the rock differs from hole to hole.
  double hole_sd_ln = 0.02;
  // The one-sided CUSUM on z = innovation / sqrt(S): C = max(0, C - z - k), alarm when
  // C > h, then C restarts from 0.
  double cusum_k = 0.75;
  double cusum_h = 6.0;
  int min_observations = 3;  // a hole's rock with fewer observations is not tracked

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// One hole's estimate of a rock's ln K: the mean of ln R - x ln W - y ln N over its
// observations of the rock (x and y the model's, eq 5.2), and its standard error.
struct HoleLnK {
  std::string hole;
  double ln_k = 0.0;
  double se = 0.0;
  int observations = 0;
};

// The estimate from one hole's observations of `rock` (rows with W, N and R positive); none
// with fewer than `min_observations`. The standard error is the rows' standard deviation over
// sqrt(n).
std::optional<HoleLnK> EstimateHoleLnK(const std::string& hole,
                                       const std::vector<Observation>& rows,
                                       const std::string& rock,
                                       const model::PenetrationRateLaw& law,
                                       int min_observations);

struct TrackPoint {
  HoleLnK hole;
  double level = 0.0, level_sd = 0.0;  // the filtered ln K and its standard deviation
  double z = 0.0;                      // the standardised innovation (0 at the first hole)
  double cusum = 0.0;
  bool alarm = false;
};

// The Kalman filter (a local level: ln K_t = ln K_{t-1} + w, y_t = ln K_t + v, var w =
// process_sd^2, var v = se_t^2 + hole_sd^2) and the CUSUM over one bit's holes in drilling
// order. The filter starts at the first hole's estimate with its variance.
std::vector<TrackPoint> TrackLnK(const std::vector<HoleLnK>& holes, const TrackSettings& settings);

}  // namespace drillkit::regression
