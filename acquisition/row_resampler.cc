#include "acquisition/row_resampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/limits.h"

namespace drillkit::acquisition {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kRowsForRate = 200;
constexpr double kMinStepS = 1e-6;
constexpr double kMaxGapS = 3600.0;

}  // namespace

RowResampler::RowResampler(NextRow next,
                           std::optional<double> rate_hz,
                           std::string path,
                           std::function<std::string()> place)
    : next_(std::move(next)), path_(std::move(path)), place_(std::move(place)) {
  while (pending_.size() < kRowsForRate) {
    IndexedRow row;
    if (!Pull(row)) break;
    pending_.push_back(std::move(row));
  }
  if (pending_.empty()) throw InputError(path_, place_(), "expected data rows");
  if (rate_hz) {
    step_s_ = 1.0 / *rate_hz;
  } else {
    std::vector<double> intervals;
    for (std::size_t i = 1; i < pending_.size(); ++i) {
      intervals.push_back(pending_[i].index - pending_[i - 1].index);
    }
    if (intervals.empty()) {
      throw InputError(path_, place_(), "expected at least two rows to find the sample interval");
    }
    std::vector<double> sorted = intervals;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median_s = sorted[sorted.size() / 2];
    // The mean of the regular intervals (within 1 % of the median): times rounded to the
    // microsecond make a 48 Hz median 48.0008 Hz, their mean 48.0000 Hz.
    double sum_s = 0.0;
    int regular = 0;
    for (const double interval : intervals) {
      if (std::abs(interval - median_s) <= 0.01 * median_s) {
        sum_s += interval;
        ++regular;
      }
    }
    step_s_ = regular > 0 ? sum_s / regular : median_s;
  }
  if (!(step_s_ >= kMinStepS && step_s_ <= kMaxGapS)) {
    throw InputError(
        path_, place_(),
        "expected a sample interval from 1e-6 s to 3600 s, got " + std::to_string(step_s_) + " s");
  }
  origin_ = pending_.front().index;
}

bool RowResampler::Pull(IndexedRow& row) {
  if (!next_(row)) return false;
  if (have_previous_ && !(row.index > previous_s_)) {
    throw InputError(path_, place_(),
                     "expected time to increase, but it goes from " + std::to_string(previous_s_) +
                         " to " + std::to_string(row.index));
  }
  // A break longer than an hour is two logs; resampling across it would make up samples
  // for all of it (a time of 1e308 would never end).
  if (have_previous_ && row.index - previous_s_ > kMaxGapS) {
    throw InputError(path_, place_(),
                     "expected rows at most 3600 s apart (drillkit's limit), but time jumps from " +
                         std::to_string(previous_s_) + " s to " + std::to_string(row.index) + " s");
  }
  if (step_s_ > 0.0 &&
      (row.index - origin_) / step_s_ > static_cast<double>(kMaxSamplesPerChannel)) {
    throw InputError(path_, place_(),
                     "expected at most " + std::to_string(kMaxSamplesPerChannel) +
                         " samples per channel (drillkit's limit), the log runs past them");
  }
  have_previous_ = true;
  previous_s_ = row.index;
  return true;
}

// Makes pending_[0].index <= t_grid < pending_[1].index (or == at the very end).
bool RowResampler::EnsureBracket() {
  const double t = origin_ + static_cast<double>(grid_) * step_s_;
  while (true) {
    while (pending_.size() < 2) {
      IndexedRow row;
      if (!Pull(row)) break;
      pending_.push_back(std::move(row));
    }
    if (pending_.size() < 2) return false;
    if (t < pending_[1].index) return t >= pending_[0].index;
    pending_.pop_front();
  }
}

std::size_t RowResampler::Read(std::size_t frames,
                               std::size_t width,
                               std::vector<double>& values,
                               std::vector<double>& index,
                               std::vector<std::pair<double, double>>& gaps) {
  values.clear();
  index.clear();
  while (index.size() < frames) {
    const double t = origin_ + static_cast<double>(grid_) * step_s_;
    if (!EnsureBracket()) {
      // The last row itself is a grid point when it falls on one.
      if (pending_.size() != 1 || std::abs(t - pending_[0].index) > 1e-6 * step_s_) break;
      values.insert(values.end(), pending_[0].values.begin(), pending_[0].values.end());
      index.push_back(t - origin_);
      ++grid_;
      pending_.clear();
      continue;
    }
    const IndexedRow& a = pending_[0];
    const IndexedRow& b = pending_[1];
    const bool gap = b.index - a.index > 2.0 * step_s_ * (1.0 + 1e-9);
    if (gap && (gaps.empty() || gaps.back().second != b.index - origin_)) {
      gaps.emplace_back(a.index - origin_, b.index - origin_);
    }
    // A grid point on a row takes the row's value, so that an unknown (NaN) neighbour does
    // not make it unknown too.
    const double w = (t - a.index) / (b.index - a.index);
    const bool on_a = w <= 1e-6, on_b = w >= 1.0 - 1e-6;
    for (std::size_t c = 0; c < width; ++c) {
      const double value = on_a   ? a.values[c]
                           : on_b ? b.values[c]
                                  : a.values[c] + w * (b.values[c] - a.values[c]);
      values.push_back(gap ? kNaN : value);
    }
    index.push_back(t - origin_);
    ++grid_;
  }
  return index.size();
}

}  // namespace drillkit::acquisition
