#include "filters/fir.h"

#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/error.h"

namespace drillkit::filters {
namespace {

// The modified Bessel function of the first kind, order 0, by its power series.
double BesselI0(double x) {
  double sum = 1.0;
  double term = 1.0;
  const double quarter_x2 = 0.25 * x * x;
  for (int k = 1; k < 500; ++k) {
    term *= quarter_x2 / (static_cast<double>(k) * k);
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return sum;
}

double WindowValue(Window window, int n, int taps, double beta) {
  if (taps == 1) return 1.0;
  const double x = 2.0 * std::numbers::pi * n / (taps - 1);
  switch (window) {
    case Window::kRectangular:
      return 1.0;
    case Window::kHamming:
      return 0.54 - 0.46 * std::cos(x);
    case Window::kHann:
      return 0.5 - 0.5 * std::cos(x);
    case Window::kBlackman:
      return 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x);
    case Window::kKaiser: {
      const double r = 2.0 * n / (taps - 1) - 1.0;
      return BesselI0(beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / BesselI0(beta);
    }
  }
  return 1.0;
}

constexpr std::pair<std::string_view, Window> kWindowNames[] = {
    {"hamming", Window::kHamming},
    {"hann", Window::kHann},
    {"blackman", Window::kBlackman},
    {"kaiser", Window::kKaiser},
    {"rectangular", Window::kRectangular}};

}  // namespace

std::optional<Window> WindowFromName(std::string_view name) {
  for (const auto& [text, window] : kWindowNames) {
    if (text == name) return window;
  }
  return std::nullopt;
}

std::vector<std::string> WindowNames() {
  std::vector<std::string> names;
  for (const auto& entry : kWindowNames) names.emplace_back(entry.first);
  return names;
}

std::vector<double> WindowValues(Window window,
                                 std::size_t length,
                                 bool periodic,
                                 double kaiser_beta) {
  const int points = static_cast<int>(length) + (periodic ? 1 : 0);
  std::vector<double> w(length);
  for (std::size_t n = 0; n < length; ++n)
    w[n] = WindowValue(window, static_cast<int>(n), points, kaiser_beta);
  return w;
}

std::vector<double> FirLowPass(
    int order, double cutoff_hz, double sample_rate_hz, Window window, double kaiser_beta) {
  if (order < 1 || order > kMaxFirOrder) {
    throw Error("the FIR order must be from 1 to " + std::to_string(kMaxFirOrder));
  }
  if (!(sample_rate_hz > 0.0)) throw Error("the sample rate must be positive");
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
    throw Error("the cutoff " + std::to_string(cutoff_hz) +
                " Hz must lie between 0 and the Nyquist " + "frequency " +
                std::to_string(0.5 * sample_rate_hz) + " Hz");
  }
  if (window == Window::kKaiser && !(kaiser_beta >= 0.0)) throw Error("Kaiser beta must be >= 0");
  const int taps = order + 1;
  const double fc = cutoff_hz / sample_rate_hz;  // cycles per sample
  const double middle = 0.5 * order;
  const std::vector<double> w =
      WindowValues(window, static_cast<std::size_t>(taps), false, kaiser_beta);
  std::vector<double> h(static_cast<std::size_t>(taps));
  for (int n = 0; n < taps; ++n) {
    const double m = n - middle;
    const double ideal =
        m == 0.0 ? 2.0 * fc : std::sin(2.0 * std::numbers::pi * fc * m) / (std::numbers::pi * m);
    h[static_cast<std::size_t>(n)] = ideal * w[static_cast<std::size_t>(n)];
  }
  const double dc = std::accumulate(h.begin(), h.end(), 0.0);
  for (double& v : h) v /= dc;
  return h;
}

FirFilter::FirFilter(std::vector<double> taps, const FilterKernels& kernels)
    : taps_(std::move(taps)),
      reversed_(taps_.rbegin(), taps_.rend()),
      history_(taps_.size(), 0.0),
      kernels_(&kernels) {
  if (taps_.empty()) throw Error("a FIR filter needs at least one tap");
}

void FirFilter::Reset() {
  std::fill(history_.begin(), history_.end(), 0.0);
  position_ = 0;
}

void FirFilter::SetSteadyState(double level) {
  std::fill(history_.begin(), history_.end(), level);
}

double FirFilter::Process(double x) {
  position_ = position_ == 0 ? history_.size() - 1 : position_ - 1;
  history_[position_] = x;
  // y = sum h[k] x[n - k]: history_[position_ + k] (wrapped) is x[n - k].
  double y = 0.0;
  const std::size_t size = history_.size();
  const std::size_t first = size - position_;  // taps before the wrap
  for (std::size_t k = 0; k < first; ++k) y += taps_[k] * history_[position_ + k];
  for (std::size_t k = first; k < size; ++k) y += taps_[k] * history_[k - first];
  return y;
}

void FirFilter::ProcessBlock(std::span<const double> in, std::span<double> out) {
  if (out.size() < in.size()) throw std::logic_error("the output block is shorter than the input");
  if (in.empty()) return;
  // On a straight line, [the taps - 1 newest inputs, oldest first, then the block], each
  // output is one contiguous dot product with the reversed taps (the vector kernels'
  // correlate); the circular history Process uses is rebuilt from the line's end.
  const std::size_t m = taps_.size();
  line_.resize(m - 1 + in.size());
  for (std::size_t k = 0; k + 1 < m; ++k) line_[k] = history_[(position_ + m - 2 - k) % m];
  std::copy(in.begin(), in.end(), line_.begin() + static_cast<long>(m - 1));
  kernels_->correlate(reversed_.data(), m, line_.data(), in.size(), out.data());
  for (std::size_t j = 0; j < m; ++j) history_[j] = line_[line_.size() - 1 - j];
  position_ = 0;
}

}  // namespace drillkit::filters
