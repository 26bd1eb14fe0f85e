#include "filters/zero_phase.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "filters/fft_convolution.h"
#include "filters/fir.h"

namespace drillkit::filters {
namespace {

std::vector<double> OddTaps(std::span<const double> taps) {
  if (taps.size() % 2 == 0) throw Error("delay compensation needs an odd number of taps");
  return {taps.begin(), taps.end()};
}

// [2 x0 - x[pad..1], x, 2 xN - x[N-2..N-1-pad]].
std::vector<double> OddExtension(std::span<const double> x, std::size_t pad) {
  std::vector<double> out;
  out.reserve(x.size() + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) out.push_back(2.0 * x.front() - x[i]);
  out.insert(out.end(), x.begin(), x.end());
  const std::size_t n = x.size();
  for (std::size_t i = 1; i <= pad; ++i) out.push_back(2.0 * x.back() - x[n - 1 - i]);
  return out;
}

void CheckLength(std::size_t n, std::size_t pad) {
  if (n <= pad) {
    throw Error("the record (" + std::to_string(n) + " samples) must be longer than the padding (" +
                std::to_string(pad) + " samples) of zero-phase filtering");
  }
}

// Runs `filter` forward and backward over the (extended) record.
template <typename Filter>
std::vector<double> TwoPass(Filter& filter,
                            std::span<const double> x,
                            std::size_t pad,
                            bool steady) {
  std::vector<double> ext =
      pad > 0 ? OddExtension(x, pad) : std::vector<double>(x.begin(), x.end());
  std::vector<double> y(ext.size());
  filter.Reset();
  if (steady) filter.SetSteadyState(ext.front());
  filter.ProcessBlock(ext, y);
  std::reverse(y.begin(), y.end());
  filter.Reset();
  if (steady) filter.SetSteadyState(y.front());
  filter.ProcessBlock(std::vector<double>(y), y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + static_cast<long>(pad), y.end() - static_cast<long>(pad));
}

}  // namespace

std::size_t PadLength(const SosCoefficients& sos, EdgePolicy policy) {
  switch (policy) {
    case EdgePolicy::kNone:
      return 0;
    case EdgePolicy::kMatlab: {
      std::size_t order = 0;
      for (const Biquad& q : sos) order += (q.a2 == 0.0 && q.b2 == 0.0) ? 1 : 2;
      return 3 * order;
    }
    case EdgePolicy::kScipy:
      break;
  }
  std::size_t zero_b = 0, zero_a = 0;
  for (const Biquad& q : sos) {
    zero_b += q.b2 == 0.0 ? 1 : 0;
    zero_a += q.a2 == 0.0 ? 1 : 0;
  }
  return 3 * (2 * sos.size() + 1 - std::min(zero_b, zero_a));
}

std::size_t PadLength(std::span<const double> taps, EdgePolicy policy) {
  switch (policy) {
    case EdgePolicy::kNone:
      return 0;
    case EdgePolicy::kMatlab:
      return 3 * (taps.size() - 1);
    case EdgePolicy::kScipy:
      break;
  }
  return 3 * taps.size();
}

std::vector<double> FiltFilt(const SosCoefficients& sos,
                             std::span<const double> x,
                             EdgePolicy policy) {
  const std::size_t pad = PadLength(sos, policy);
  CheckLength(x.size(), pad);
  SosFilter filter(sos);
  return TwoPass(filter, x, pad, policy != EdgePolicy::kNone);
}

std::vector<double> FiltFilt(std::span<const double> taps,
                             std::span<const double> x,
                             EdgePolicy policy) {
  const std::size_t pad = PadLength(taps, policy);
  CheckLength(x.size(), pad);
  std::vector<double> h(taps.begin(), taps.end());
  const bool steady = policy != EdgePolicy::kNone;
  if (ChooseConvolutionMethod(taps.size(), x.size() + 2 * pad) == ConvolutionMethod::kFft) {
    FftConvolver filter(std::move(h));
    return TwoPass(filter, x, pad, steady);
  }
  FirFilter filter(std::move(h));
  return TwoPass(filter, x, pad, steady);
}

std::vector<double> FilterDelayCompensated(std::span<const double> taps,
                                           std::span<const double> x) {
  DelayCompensatedFir filter(taps);
  std::vector<double> y;
  y.reserve(x.size());
  for (const double v : x) filter.Push(v, y);
  filter.Finish(y);
  return y;
}

DelayCompensatedFir::DelayCompensatedFir(std::span<const double> taps)
    : filter_(OddTaps(taps)), delay_((taps.size() - 1) / 2) {}

void DelayCompensatedFir::Push(double x, std::vector<double>& out) {
  if (pushed_ == 0) filter_.SetSteadyState(x);
  const double y = filter_.Process(x);
  if (pushed_++ >= delay_) out.push_back(y);
  last_ = x;
}

void DelayCompensatedFir::Finish(std::vector<double>& out) {
  if (pushed_ == 0) return;
  for (std::size_t n = pushed_; n < pushed_ + delay_; ++n) {
    const double y = filter_.Process(last_);
    if (n >= delay_) out.push_back(y);
  }
}

}  // namespace drillkit::filters
