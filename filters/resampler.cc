#include "filters/resampler.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/number_format.h"
#include "filters/decimator.h"
#include "filters/response.h"

namespace drillkit::filters {
namespace {

constexpr double kKaiserBeta = 8.0;
constexpr double kCutoffOfOutputNyquist = 0.9;
constexpr int kKernelGrid = 512;  // table points a sample

}  // namespace

bool IsWholeRatio(double ratio) {
  return std::abs(ratio - std::round(ratio)) <= 1e-6 * ratio;
}

InterpolatingResampler::InterpolatingResampler(double ratio,
                                               SosCoefficients anti_alias,
                                               double sample_rate_hz)
    : ratio_(ratio), filter_(anti_alias) {
  if (!(ratio > 1.0) || !std::isfinite(ratio)) {
    throw Error("an interpolating resampler needs more than one input an output, got " +
                Significant(ratio));
  }
  const double output_rate_hz = sample_rate_hz / ratio;
  const double corner_hz = Summarize(anti_alias, sample_rate_hz).minus3db_hz;
  if (corner_hz >= 0.5 * output_rate_hz) {
    throw Error("resampling to " + Significant(output_rate_hz) +
                " Hz leaves the anti-alias filter (-3 dB at " + Significant(corner_hz) +
                " Hz) above the new Nyquist frequency");
  }
  stride_ = ratio < 4.0 ? 1 : static_cast<int>(std::floor(ratio / 2.0));
  step_ = ratio / stride_;
  // Kaiser's estimate N = (A - 8) / (2.285 dw) taps for A = 80 dB and dw = 2 pi / (10 step):
  // about 50 step.
  half_taps_ = std::max(8, static_cast<int>(std::ceil(25.0 * step_)));
  // h(u) = c sinc(c u) w(u) at kept offset u, c the cutoff over the kept stream's Nyquist,
  // w Kaiser's over |u| < half_taps.
  const double c = kCutoffOfOutputNyquist / step_;
  const double i0_beta = std::cyl_bessel_i(0.0, kKaiserBeta);
  kernel_.resize(static_cast<std::size_t>(half_taps_) * kKernelGrid + 2, 0.0);
  for (std::size_t k = 0; k + 1 < kernel_.size(); ++k) {
    const double u = static_cast<double>(k) / kKernelGrid;
    const double edge = u / half_taps_;
    if (edge >= 1.0) break;
    const double x = std::numbers::pi * c * u;
    const double sinc = x == 0.0 ? 1.0 : std::sin(x) / x;
    kernel_[k] =
        c * sinc * std::cyl_bessel_i(0.0, kKaiserBeta * std::sqrt(1.0 - edge * edge)) / i0_beta;
  }
}

double InterpolatingResampler::Kernel(double u) const {
  const double x = std::abs(u) * kKernelGrid;
  const auto i = static_cast<std::size_t>(x);
  if (i + 1 >= kernel_.size()) return 0.0;
  const double f = x - static_cast<double>(i);
  return kernel_[i] + f * (kernel_[i + 1] - kernel_[i]);
}

void InterpolatingResampler::SetSteadyState(double level) {
  filter_.SetSteadyState(level);
  level_ = level;
}

double InterpolatingResampler::Kept(std::int64_t j) const {
  if (j < first_) return kept_.empty() || first_ == 0 ? level_ : kept_.front();
  const auto at = static_cast<std::size_t>(j - first_);
  if (at >= kept_.size()) return kept_.empty() ? level_ : kept_.back();
  return kept_[at];
}

void InterpolatingResampler::Emit(std::vector<double>& out, bool flushing) {
  const auto kept_count = first_ + static_cast<std::int64_t>(kept_.size());
  for (;;) {
    const double t = static_cast<double>(next_ + 1) * ratio_ - 1.0;  // in inputs
    const double s = t / stride_;                                    // in kept samples
    const auto base = static_cast<std::int64_t>(std::floor(s));
    if (flushing ? t > static_cast<double>(received_ - 1) + 1e-9
                 : base + half_taps_ >= kept_count) {
      break;
    }
    double sum = 0.0, weights = 0.0;
    for (std::int64_t j = base - half_taps_ + 1; j <= base + half_taps_; ++j) {
      const double w = Kernel(s - static_cast<double>(j));
      sum += w * Kept(j);
      weights += w;
    }
    out.push_back(sum / weights);
    ++next_;
  }
  // Keep only the samples the next output can reach.
  const double next_s = (static_cast<double>(next_ + 1) * ratio_ - 1.0) / stride_;
  const std::int64_t drop = static_cast<std::int64_t>(std::floor(next_s)) - half_taps_ - first_;
  if (drop > 4096 && drop <= static_cast<std::int64_t>(kept_.size())) {
    kept_.erase(kept_.begin(), kept_.begin() + static_cast<std::ptrdiff_t>(drop));
    first_ += drop;
  }
}

void InterpolatingResampler::ProcessBlock(std::span<const double> in, std::vector<double>& out) {
  for (const double x : in) {
    const double y = filter_.Process(x);
    if (received_ % stride_ == 0) kept_.push_back(y);
    ++received_;
  }
  Emit(out, false);
}

void InterpolatingResampler::Flush(std::vector<double>& out) {
  Emit(out, true);
}

std::unique_ptr<Resampler> MakeResampler(double ratio,
                                         double input_rate_hz,
                                         SosCoefficients anti_alias) {
  if (!(ratio >= 1.0 - 1e-6)) {
    throw Error("cannot resample " + Significant(input_rate_hz) + " Hz by " + Significant(ratio) +
                " inputs an output: expected at least 1");
  }
  if (IsWholeRatio(ratio)) {
    return std::make_unique<Decimator>(static_cast<int>(std::lround(ratio)), std::move(anti_alias),
                                       input_rate_hz);
  }
  return std::make_unique<InterpolatingResampler>(ratio, std::move(anti_alias), input_rate_hz);
}

}  // namespace drillkit::filters
