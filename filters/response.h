#pragma once

#include <complex>
#include <span>
#include <vector>

#include "filters/iir.h"

namespace drillkit::filters {

// Frequency responses H(e^{j 2 pi f / fs}) of designed filters.
std::complex<double> Response(const SosCoefficients& sos, double f_hz, double sample_rate_hz);
std::complex<double> Response(std::span<const double> fir_taps, double f_hz, double sample_rate_hz);

// What `drillkit filter-info` reports of a low-pass: the frequencies where the magnitude
// first falls to -3 dB and -6 dB (found by bisection on a fine grid, to 1e-9 of fs), and the
// group delay at DC in samples (-d phase / d omega, by a central difference).
struct LowPassSummary {
  double minus3db_hz = 0.0;
  double minus6db_hz = 0.0;
  double dc_gain = 0.0;
  double group_delay_samples = 0.0;
};
LowPassSummary Summarize(const SosCoefficients& sos, double sample_rate_hz);
LowPassSummary Summarize(std::span<const double> fir_taps, double sample_rate_hz);

}  // namespace drillkit::filters
