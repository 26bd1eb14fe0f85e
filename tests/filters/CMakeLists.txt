drillkit_add_test(filters_test
  SOURCES state_space_test.cc filter_design_test.cc zero_phase_test.cc fft_convolution_test.cc
    spectrum_test.cc resampler_test.cc multichannel_decimator_test.cc kernels_test.cc
  DEPENDS drillkit::filters)
