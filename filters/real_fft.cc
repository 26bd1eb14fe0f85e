#include "filters/real_fft.h"

#include <fftw3.h>

#include <mutex>

#include "core/error.h"

namespace drillkit::filters {
namespace {

std::mutex& PlannerMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

struct RealFft::Plans {
  fftw_plan forward;
  fftw_plan inverse;
};

RealFft::RealFft(std::size_t n) : size_(n) {
  if (n < 2) throw Error("an FFT needs at least 2 points");
  const std::lock_guard<std::mutex> lock(PlannerMutex());
  time_ = fftw_alloc_real(n);
  fftw_complex* bins = fftw_alloc_complex(n / 2 + 1);
  spectrum_ = reinterpret_cast<std::complex<double>*>(bins);
  const int length = static_cast<int>(n);
  plans_ = new Plans{fftw_plan_dft_r2c_1d(length, time_, bins, FFTW_ESTIMATE),
                     fftw_plan_dft_c2r_1d(length, bins, time_, FFTW_ESTIMATE)};
}

RealFft::~RealFft() {
  const std::lock_guard<std::mutex> lock(PlannerMutex());
  fftw_destroy_plan(plans_->forward);
  fftw_destroy_plan(plans_->inverse);
  delete plans_;
  fftw_free(time_);
  fftw_free(spectrum_);
}

void RealFft::Forward() {
  fftw_execute(plans_->forward);
}

void RealFft::Inverse() {
  fftw_execute(plans_->inverse);
}

}  // namespace drillkit::filters
