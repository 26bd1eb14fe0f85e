#include "fitting/estimate.h"

#include <cmath>
#include <limits>

namespace drillkit::fitting {

Estimate MakeEstimate(std::string name, double value, double se, int dof) {
  if (se == 0.0) return {std::move(name), value, se, value, value};
  const double t = StudentT95(dof);
  return {std::move(name), value, se, value - t * se, value + t * se};
}

double StudentT95(int dof) {
  // Exact quantiles to dof 30; beyond, the Cornish-Fisher expansion about the normal's
  // 1.959964 (error below 1e-4 for dof > 30).
  static constexpr double kTable[] = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof < 1) return std::numeric_limits<double>::quiet_NaN();
  if (dof <= 30) return kTable[dof - 1];
  const double z = 1.959964;
  const double v = dof;
  return z + (z * z * z + z) / (4 * v) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

}  // namespace drillkit::fitting
