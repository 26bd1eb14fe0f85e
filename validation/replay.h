#pragma once

#include <array>
#include <cstdio>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "filters/zero_phase.h"
#include "model/drill_model.h"
#include "model/strata.h"
#include "regression/analysis_series.h"
#include "sim/plant.h"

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

// What a replay found, without its samples.
struct ReplaySummary {
  bool used_feed_setpoint = false;   // else the measured W drove the feed actuator
  bool used_speed_setpoint = false;  // else the measured N drove the rotary actuator
  std::array<ChannelFit, 4> overall;
  std::vector<RockFit> per_rock;  // each rock met, by name
  std::vector<Parting> partings;  // the largest three per channel, by |peak error|
};

// One replayed sample: the log's and the plant's value of each channel, NaN where unknown.
struct ReplaySample {
  double time_s = 0.0;
  double depth_ft = 0.0;
  int rock = -1;             // an index into Replayer::rock_ids, -1 outside the strata
  std::string_view rock_id;  // and its id, "" outside
  std::array<double, 4> recorded{}, simulated{};
};

struct Replay : ReplaySummary {
  std::vector<double> time_s, depth_ft;
  // The rock at the log's depth: an index into rock_ids, -1 outside the strata (a small
  // number a sample, not a name, so that a long log's replay stays small).
  std::vector<std::string> rock_ids;
  std::vector<int> rock;
  // Sample k's rock id, "" outside the strata.
  const std::string& RockAt(std::size_t k) const;
  std::array<std::vector<double>, 4> recorded, simulated;
};

// Replays a log's 10 Hz analysis series through the plant of `model` as its rows come
// (section 8.1): the recorded set-points (the measured W and N where none were recorded) and
// the bit on or off bottom drive it, 1 ms steps; the simulated depth goes through the log's
// own depth FIR and difference, so both R went through the same filter. Each sample goes to
// `each` once its simulated R is known (the FIR looks 16 rows ahead) and is kept nowhere: the
// fits are running sums, and the errors go to a temporary file (40 bytes a row) read back at
// Finish for the partings, whose threshold is known only then. Throws drillkit::Error when a
// rock of the strata is not in the model, and when the temporary file cannot be written.
class Replayer final : public regression::SeriesConsumer {
 public:
  using SampleSink = std::function<void(const ReplaySample&)>;
  Replayer(const model::DrillModel& model, const model::Strata& strata, SampleSink each = {});
  ~Replayer() override;
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  void Begin(const regression::SeriesLayout& layout) override;
  void Take(std::span<const regression::SeriesRow> rows, std::span<const double> others) override;
  // Once, after the last row.
  ReplaySummary Finish();
  const std::vector<std::string>& rock_ids() const { return rock_ids_; }

 private:
  // Running sums of one channel's fit: Welford's mean and sum of squared deviations of y,
  // and the sum of squared errors.
  struct FitSums {
    int n = 0;
    double mean = 0.0, spread = 0.0, error = 0.0;
    void Add(double y, double y_hat);
    ChannelFit Fit() const;
  };
  void Complete(ReplaySample& sample, double smooth_ft);

  const model::Strata& strata_;
  sim::PlantSettings settings_;
  sim::Plant plant_;
  SampleSink each_;
  ReplaySummary summary_;
  double rate_hz_ = 10.0;
  int steps_ = 100;
  int feed_sp_ = -1, speed_sp_ = -1;
  std::size_t width_ = 0;
  bool started_ = false;
  sim::PlantState state_;
  std::optional<filters::DelayCompensatedFir> fir_;
  std::vector<double> smooth_;        // the FIR's outputs not yet matched to their sample
  std::deque<ReplaySample> pending_;  // samples waiting for their simulated R
  double previous_smooth_ft_ = 0.0;
  std::size_t completed_ = 0;
  std::vector<std::string> rock_ids_;
  std::array<FitSums, 4> overall_;
  std::vector<std::array<FitSums, 4>> by_rock_;  // per rock_ids_ entry
  std::array<double, 4> magnitude_sum_{};        // sum |y| where both are known
  std::FILE* errors_ = nullptr;                  // per sample: time, simulated less recorded
};

// The same over a series held whole, its samples kept (for a caller that wants them all).
Replay ReplayLog(const regression::AnalysisSeries& series,
                 const model::DrillModel& model,
                 const model::Strata& strata);

}  // namespace drillkit::validation
