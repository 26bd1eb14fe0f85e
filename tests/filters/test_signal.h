#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::testing {

// The test signal of tests/filters/golden/make_golden.py: 0.3 sin(2 pi 0.2 t) +
// 0.1 sin(2 pi 0.37 fs t) + 0.05 t / t_end, plus 1 from sample n/4 on.
inline std::vector<double> GoldenTestSignal(int n, double fs) {
  std::vector<double> x(static_cast<std::size_t>(n));
  const double t_end = (n - 1) / fs;
  for (int k = 0; k < n; ++k) {
    const double t = k / fs;
    x[static_cast<std::size_t>(k)] = 0.3 * std::sin(2 * std::numbers::pi * 0.2 * t) +
                                     0.1 * std::sin(2 * std::numbers::pi * 0.37 * fs * t) +
                                     0.05 * t / t_end + (k >= n / 4 ? 1.0 : 0.0);
  }
  return x;
}

// One of the SciPy golden files of tests/filters/golden/.
inline nlohmann::json FilterGolden(const std::string& name) {
  return ReadJsonFile(SourcePath("tests/filters/golden/" + name));
}

}  // namespace drillkit::testing
