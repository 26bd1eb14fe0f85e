#pragma once

#include <array>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "regression/analysis_series.h"

namespace drillkit::validation {

// The channels a replay compares (section 8.1): feed pressure, rotation pressure, rotary
// speed, penetration rate.
enum Channel { kFeed = 0, kRot = 1, kRpm = 2, kRate = 3 };
inline constexpr std::array<const char*, 4> kChannelNames = {"feed_psi", "rot_psi", "rpm",
                                                             "rate_ft_per_hr"};

// Fit % = 100 (1 - ||y - y_hat|| / ||y - mean y||) over the samples where both are known,
// and the RMS error.
struct ChannelFit {
  double fit_percent = 0.0;
  double rms_error = 0.0;
  int samples = 0;
};

struct RockFit {
  std::string rock;
  std::array<ChannelFit, 4> channels;
};

// A stretch where simulation and log part: the error beyond three times its RMS (and 5 %
// of the channel's mean) for at least 0.5 s, like the rotation-pressure spike at 160 s of
// figure 8.1.
struct Parting {
  Channel channel = kFeed;
  double start_s = 0.0;
  double end_s = 0.0;
  double peak_error = 0.0;  // signed, simulated less recorded, at the largest |error|
};

struct Replay {
  bool used_feed_setpoint = false;   // else the measured W drove the feed actuator
  bool used_speed_setpoint = false;  // else the measured N drove the rotary actuator
  std::vector<double> time_s, depth_ft;
  // The rock at the log's depth: an index into rock_ids, -1 outside the strata (a small
  // number a sample, not a name, so that a long log's replay stays small).
  std::vector<std::string> rock_ids;
  std::vector<int> rock;
  // Sample k's rock id, "" outside the strata.
  const std::string& RockAt(std::size_t k) const;
  std::array<std::vector<double>, 4> recorded, simulated;
  std::array<ChannelFit, 4> overall;
  std::vector<RockFit> per_rock;
  std::vector<Parting> partings;  // the largest three per channel, by |peak error|
};

// Replays a log's 10 Hz analysis series through the plant of `model` (section 8.1): the
// recorded set-points (the measured W and N where none were recorded) and the bit on or off
// bottom drive it, 1 ms steps; the simulated depth goes through the log's own depth FIR
// and difference, so both R went through the same filter. Throws drillkit::Error when a
// rock of the strata is not in the model.
Replay ReplayLog(const regression::AnalysisSeries& series,
                 const model::DrillModel& model,
                 const model::Strata& strata);

}  // namespace drillkit::validation
