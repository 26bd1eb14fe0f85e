#include "validation/replay.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "core/error.h"
#include "filters/fir.h"

namespace drillkit::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A sample's line in the errors file.
struct ErrorRecord {
  double time_s;
  std::array<double, 4> error;  // simulated less recorded, NaN where either is unknown
};

}  // namespace

const std::string& Replay::RockAt(std::size_t k) const {
  static const std::string kNone;
  return rock[k] < 0 ? kNone : rock_ids[static_cast<std::size_t>(rock[k])];
}

void Replayer::FitSums::Add(double y, double y_hat) {
  ++n;
  const double delta = y - mean;
  mean += delta / static_cast<double>(n);
  spread += delta * (y - mean);
  error += (y - y_hat) * (y - y_hat);
}

// Fit % = 100 (1 - ||y - y_hat|| / ||y - mean y||) and the RMS error.
ChannelFit Replayer::FitSums::Fit() const {
  if (n == 0) return {kNaN, kNaN, 0};
  return {spread > 0.0 ? 100.0 * (1.0 - std::sqrt(error / spread)) : kNaN,
          std::sqrt(error / static_cast<double>(n)), n};
}

Replayer::Replayer(const model::DrillModel& model, const model::Strata& strata, SampleSink each)
    : strata_(strata), plant_(model, strata, settings_), each_(std::move(each)) {}

Replayer::~Replayer() {
  if (errors_ != nullptr) std::fclose(errors_);
}

void Replayer::Begin(const regression::SeriesLayout& layout) {
  rate_hz_ = layout.rate_hz;
  feed_sp_ = layout.OtherColumn(acquisition::Quantity::kFeedSetpoint);
  speed_sp_ = layout.OtherColumn(acquisition::Quantity::kRotarySpeedSetpoint);
  width_ = layout.other_names.size();
  summary_.used_feed_setpoint = feed_sp_ >= 0;
  summary_.used_speed_setpoint = speed_sp_ >= 0;
  steps_ = static_cast<int>(std::lround(1.0 / (rate_hz_ * settings_.step_s)));
  // The simulated R as the log's was made: the depth FIR with its delay removed, then the
  // first difference (section 5.1).
  fir_.emplace(
      filters::FirLowPass(filters::kDepthFilterOrder, filters::kDepthFilterCutoffHz, rate_hz_));
  errors_ = std::tmpfile();
  if (errors_ == nullptr) {
    throw Error(std::string("cannot make the replay's temporary file: ") + std::strerror(errno));
  }
}

void Replayer::Take(std::span<const regression::SeriesRow> rows, std::span<const double> others) {
  for (std::size_t m = 0; m < rows.size(); ++m) {
    const regression::SeriesRow& row = rows[m];
    const auto input = [&](int column, double measured) {
      const double v =
          column >= 0 ? others[m * width_ + static_cast<std::size_t>(column)] : measured;
      return std::isfinite(v) ? v : 0.0;
    };
    if (!started_) {
      const double first_depth = std::isfinite(row.depth_ft) ? row.depth_ft : 0.0;
      state_ =
          plant_.Initial(first_depth, input(speed_sp_, row.rpm), input(feed_sp_, row.feed_psi));
      started_ = true;
    }
    ReplaySample sample;
    sample.time_s = row.time_s;
    sample.depth_ft = row.depth_ft;
    if (row.depth_ft >= strata_.top_ft() && row.depth_ft <= strata_.bottom_ft()) {
      const std::string& id = strata_.LayerAt(row.depth_ft).rock_id;
      const auto known = std::find(rock_ids_.begin(), rock_ids_.end(), id);
      sample.rock = static_cast<int>(known - rock_ids_.begin());
      if (known == rock_ids_.end()) {
        rock_ids_.push_back(id);
        by_rock_.emplace_back();
      }
    }
    sample.recorded = {row.feed_psi, row.rot_psi, row.rpm,
                       row.on_bottom ? row.rate_ft_per_hr : kNaN};
    sample.simulated = {state_.feed_psi, state_.rot_psi, state_.speed_rpm, kNaN};
    pending_.push_back(sample);
    fir_->Push(state_.depth_ft, smooth_);
    const sim::PlantInputs inputs{input(speed_sp_, row.rpm), input(feed_sp_, row.feed_psi),
                                  row.on_bottom};
    for (int k = 0; k < steps_; ++k) plant_.Advance(state_, inputs);
    for (const double smooth_ft : smooth_) {
      Complete(pending_.front(), smooth_ft);
      pending_.pop_front();
    }
    smooth_.clear();
  }
}

void Replayer::Complete(ReplaySample& sample, double smooth_ft) {
  if (completed_++ > 0)
    sample.simulated[kRate] = (smooth_ft - previous_smooth_ft_) * rate_hz_ * 3600.0;
  previous_smooth_ft_ = smooth_ft;
  if (sample.rock >= 0) sample.rock_id = rock_ids_[static_cast<std::size_t>(sample.rock)];
  ErrorRecord record{sample.time_s, {}};
  for (std::size_t c = 0; c < 4; ++c) {
    const double y = sample.recorded[c], y_hat = sample.simulated[c];
    record.error[c] = y_hat - y;
    if (!std::isfinite(y) || !std::isfinite(y_hat)) continue;
    overall_[c].Add(y, y_hat);
    if (sample.rock >= 0) by_rock_[static_cast<std::size_t>(sample.rock)][c].Add(y, y_hat);
    magnitude_sum_[c] += std::abs(y);
  }
  if (std::fwrite(&record, sizeof record, 1, errors_) != 1) {
    throw Error(std::string("cannot write the replay's temporary file: ") + std::strerror(errno));
  }
  if (each_) each_(sample);
}

ReplaySummary Replayer::Finish() {
  if (!started_) return summary_;
  fir_->Finish(smooth_);
  for (const double smooth_ft : smooth_) {
    Complete(pending_.front(), smooth_ft);
    pending_.pop_front();
  }
  smooth_.clear();
  for (std::size_t c = 0; c < 4; ++c) summary_.overall[c] = overall_[c].Fit();
  std::map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < rock_ids_.size(); ++i) by_name[rock_ids_[i]] = i;
  for (const auto& [name, rock] : by_name) {
    RockFit f;
    f.rock = name;
    for (std::size_t c = 0; c < 4; ++c) f.channels[c] = by_rock_[rock][c].Fit();
    summary_.per_rock.push_back(f);
  }
  // A stretch where simulation and log part: the error beyond three times its RMS (and 5 %
  // of the channel's mean) for at least 0.5 s. The errors are read back once for all four.
  std::array<double, 4> threshold{};
  for (std::size_t c = 0; c < 4; ++c) {
    threshold[c] = overall_[c].n == 0
                       ? kNaN
                       : std::max(3.0 * summary_.overall[c].rms_error,
                                  0.05 * magnitude_sum_[c] / static_cast<double>(overall_[c].n));
  }
  const std::size_t min_run = static_cast<std::size_t>(std::lround(0.5 * rate_hz_));
  std::array<std::vector<Parting>, 4> found;
  std::array<Parting, 4> current;
  std::array<std::size_t, 4> run{};  // samples in the open run, 0 when none is open
  double previous_s = 0.0;
  const auto close = [&](std::size_t c) {
    if (run[c] == 0) return;
    current[c].end_s = previous_s;
    if (run[c] >= min_run) found[c].push_back(current[c]);
    run[c] = 0;
  };
  std::rewind(errors_);
  ErrorRecord record;
  while (std::fread(&record, sizeof record, 1, errors_) == 1) {
    for (std::size_t c = 0; c < 4; ++c) {
      const double e = record.error[c];
      const bool beyond = std::isfinite(e) && std::abs(e) > threshold[c];
      if (!beyond) {
        close(c);
        continue;
      }
      if (run[c] == 0) current[c] = {static_cast<Channel>(c), record.time_s, record.time_s, e};
      if (std::abs(e) > std::abs(current[c].peak_error)) current[c].peak_error = e;
      ++run[c];
    }
    previous_s = record.time_s;
  }
  if (std::ferror(errors_)) {
    throw Error(std::string("cannot read the replay's temporary file: ") + std::strerror(errno));
  }
  for (std::size_t c = 0; c < 4; ++c) {
    close(c);
    std::sort(found[c].begin(), found[c].end(), [](const Parting& a, const Parting& b) {
      return std::abs(a.peak_error) > std::abs(b.peak_error);
    });
    if (found[c].size() > 3) found[c].resize(3);
    for (const Parting& p : found[c]) summary_.partings.push_back(p);
  }
  return summary_;
}

Replay ReplayLog(const regression::AnalysisSeries& series,
                 const model::DrillModel& model,
                 const model::Strata& strata) {
  Replay r;
  const std::size_t n = series.rows.size();
  for (std::vector<double>* v : {&r.time_s, &r.depth_ft}) v->reserve(n);
  for (std::size_t c = 0; c < 4; ++c) {
    r.recorded[c].reserve(n);
    r.simulated[c].reserve(n);
  }
  r.rock.reserve(n);
  Replayer replayer(model, strata, [&](const ReplaySample& s) {
    r.time_s.push_back(s.time_s);
    r.depth_ft.push_back(s.depth_ft);
    r.rock.push_back(s.rock);
    for (std::size_t c = 0; c < 4; ++c) {
      r.recorded[c].push_back(s.recorded[c]);
      r.simulated[c].push_back(s.simulated[c]);
    }
  });
  replayer.Begin(series);
  replayer.Take(series.rows, series.others);
  static_cast<ReplaySummary&>(r) = replayer.Finish();
  r.rock_ids = replayer.rock_ids();
  return r;
}

}  // namespace drillkit::validation
