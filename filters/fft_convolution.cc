#include "filters/fft_convolution.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "filters/fir.h"
#include "filters/real_fft.h"

namespace drillkit::filters {
namespace {

// Operations of one overlap-save block: a forward and an inverse real FFT and the spectrum
// product, against a direct form whose multiply-add per tap the compiler vectorises.
double FftBlockCost(std::size_t n) {
  const double size = static_cast<double>(n);
  return 5.0 * size * std::log2(size) + 4.0 * size;
}

double FftCostPerOutput(std::size_t taps, std::size_t n) {
  return FftBlockCost(n) / static_cast<double>(n - taps + 1);
}

}  // namespace

std::size_t OverlapSaveFftSize(std::size_t taps) {
  std::size_t best = 1;
  while (best < 2 * taps) best *= 2;
  for (std::size_t n = best * 2; n <= best * 64; n *= 2) {
    if (FftCostPerOutput(taps, n) < FftCostPerOutput(taps, best)) best = n;
  }
  return best;
}

ConvolutionMethod ChooseConvolutionMethod(std::size_t taps, std::size_t samples) {
  if (taps < 2 || samples == 0) return ConvolutionMethod::kDirect;
  const std::size_t n = OverlapSaveFftSize(taps);
  const std::size_t per_block = n - taps + 1;
  const double blocks = std::ceil(static_cast<double>(samples) / static_cast<double>(per_block));
  const double direct = static_cast<double>(taps) * static_cast<double>(samples);
  return blocks * FftBlockCost(n) < direct ? ConvolutionMethod::kFft : ConvolutionMethod::kDirect;
}

FftConvolver::FftConvolver(std::vector<double> taps, std::size_t fft_size) : taps_(taps.size()) {
  if (taps.empty()) throw Error("a FIR filter needs at least one tap");
  const std::size_t n = fft_size == 0 ? OverlapSaveFftSize(taps.size()) : fft_size;
  if (n < taps.size() + 1 || (n & (n - 1)) != 0) {
    throw Error("the FFT length " + std::to_string(n) +
                " must be a power of two above the filter's " + std::to_string(taps.size()) +
                " taps");
  }
  fft_ = std::make_unique<RealFft>(n);
  const std::span<double> time = fft_->time();
  std::fill(time.begin(), time.end(), 0.0);
  std::copy(taps.begin(), taps.end(), time.begin());
  fft_->Forward();
  const double scale = 1.0 / static_cast<double>(n);  // the inverse transform's factor n
  taps_spectrum_.resize(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) taps_spectrum_[k] = scale * fft_->spectrum()[k];
  history_.assign(taps_ - 1, 0.0);
}

FftConvolver::~FftConvolver() = default;
FftConvolver::FftConvolver(FftConvolver&&) noexcept = default;
FftConvolver& FftConvolver::operator=(FftConvolver&&) noexcept = default;

std::size_t FftConvolver::fft_size() const {
  return fft_->size();
}

void FftConvolver::Reset() {
  std::fill(history_.begin(), history_.end(), 0.0);
}

void FftConvolver::SetSteadyState(double level) {
  std::fill(history_.begin(), history_.end(), level);
}

void FftConvolver::ProcessBlock(std::span<const double> in, std::span<double> out) {
  if (out.size() < in.size()) throw std::logic_error("the output block is shorter than the input");
  const std::span<double> time = fft_->time();
  const std::span<std::complex<double>> spectrum = fft_->spectrum();
  const std::size_t keep = taps_ - 1;
  const std::size_t per_block = time.size() - keep;
  for (std::size_t done = 0; done < in.size();) {
    const std::size_t count = std::min(per_block, in.size() - done);
    const auto chunk = in.subspan(done, count);
    // [history, chunk, zeros]: the zeros reach only outputs beyond the chunk, which are
    // dropped, and the circular wrap lands in the first taps - 1 outputs, also dropped.
    std::copy(history_.begin(), history_.end(), time.begin());
    std::copy(chunk.begin(), chunk.end(), time.begin() + static_cast<long>(keep));
    std::fill(time.begin() + static_cast<long>(keep + count), time.end(), 0.0);
    // The next chunk's history: the last taps - 1 samples of [history, chunk].
    std::copy_n(time.begin() + static_cast<long>(count), keep, history_.begin());
    fft_->Forward();
    for (std::size_t k = 0; k < spectrum.size(); ++k) spectrum[k] *= taps_spectrum_[k];
    fft_->Inverse();
    std::copy_n(time.begin() + static_cast<long>(keep), count,
                out.begin() + static_cast<long>(done));
    done += count;
  }
}

std::vector<double> Convolve(std::span<const double> taps,
                             std::span<const double> x,
                             ConvolutionMethod method) {
  if (method == ConvolutionMethod::kAuto) method = ChooseConvolutionMethod(taps.size(), x.size());
  std::vector<double> y(x.size());
  std::vector<double> h(taps.begin(), taps.end());
  if (method == ConvolutionMethod::kFft) {
    FftConvolver(std::move(h)).ProcessBlock(x, y);
  } else {
    FirFilter(std::move(h)).ProcessBlock(x, y);
  }
  return y;
}

}  // namespace drillkit::filters
