#pragma once

#include <complex>
#include <cstddef>
#include <span>

namespace drillkit::filters {

// An n-point real FFT pair on buffers it owns, with FFTW3: Forward takes time() to the
// n / 2 + 1 bins of spectrum(), Inverse takes spectrum() back to time() scaled by n (FFTW's
// unnormalised transforms) and overwrites spectrum(). Plans are made with FFTW_ESTIMATE
// (no timing runs: the same plan, and so the same rounding, every run) under a lock shared
// by every RealFft, since FFTW's planner is not thread-safe; one object is used by one
// thread at a time.
class RealFft {
 public:
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return size_; }
  std::span<double> time() { return {time_, size_}; }
  std::span<std::complex<double>> spectrum() { return {spectrum_, size_ / 2 + 1}; }
  void Forward();
  void Inverse();

 private:
  struct Plans;
  std::size_t size_;
  double* time_;
  std::complex<double>* spectrum_;  // FFTW's fftw_complex has std::complex's layout
  Plans* plans_;
};

}  // namespace drillkit::filters
