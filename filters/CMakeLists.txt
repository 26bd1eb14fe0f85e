find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

drillkit_add_library(filters
  SOURCES state_space.cc delay.cc iir.cc fir.cc response.cc zero_phase.cc decimator.cc resampler.cc multichannel_decimator.cc
    real_fft.cc fft_convolution.cc spectrum.cc kernels.cc
  DEPENDS drillkit::core Eigen3::Eigen PkgConfig::FFTW3)
