#pragma once

#include <string>

#include "acquisition/quantity.h"
#include "core/units.h"
#include "regression/observation_table.h"

namespace drillkit::cli {

// The units the fit's tables and the report's axes are in, and the factors that bring the laws'
// coefficients there from drillkit's: with R_u = c_R R, W_u = c_W W, P_u = c_P P and (R/N)_u = c_rn
// R/N, R = K W^x N^y gives K_u = c_R K c_W^-x; P_dist = a W^b gives a_u = c_P a c_W^-b; Warren's
// [K1 + K2 sqrt(R/N)] W gives K1_u = K1 c_P / c_W and K2_u = K2 c_P / (c_W sqrt(c_rn)); the
// droop's k (rev/min per psi) becomes k / c_P. Exponents are the same in any units.
struct LawUnits {
  std::string r = "ft/hr", w, p, rn = "in/rev", depth = "ft";
  double c_r = 1.0, c_w = 1.0, c_p = 1.0, c_rn = 1.0, c_depth = 1.0;

  LawUnits(UnitSystem units, const regression::ObservedQuantities& q) {
    const bool feed = q.w == acquisition::Quantity::kFeedPressure;
    const bool pressure = q.rotation == acquisition::Quantity::kRotationPressure;
    w = feed ? "psi" : "klbf";
    p = pressure ? "psi" : "ft-lbf";
    if (units != UnitSystem::kSi) return;
    const auto in_si = [](const char* column) { return ColumnInSi(column).factor; };
    r = "m/hr", rn = "mm/rev", depth = "m";
    c_r = in_si("r_ft_per_hr"), c_rn = in_si("r_in_per_rev"), c_depth = in_si("d_ft");
    w = feed ? "kPa" : "kN", c_w = in_si(feed ? "w_psi" : "w_klbf");
    p = pressure ? "kPa" : "kN-m", c_p = in_si(pressure ? "p_psi" : "p_ft_lbf");
  }
};

}  // namespace drillkit::cli
