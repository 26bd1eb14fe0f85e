#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "regression/observation_table.h"
#include "regression/rock_fits.h"

namespace drillkit::regression {

// The physical and data screens of a rate observation (FitSettings): the reason it is
// unusable, or empty. The physical screens come first, so that the feed test's N of 0.02
// rev/min and R of zero or less is named as the bit not rotating rather than as a number out
// of range.
std::string RateScreen(const Observation& o, const FitSettings& s);

// The screens of a P_dist observation: W and P_dist positive, the window valid, the bit
// turning (without rotation the rotation load is no cutting torque); the reason, or empty.
std::string DistScreen(const Observation& o, const FitSettings& s);

// A rock's observations as the fits read them, gathered from the table in one pass with the
// screens above applied: each column indexed by position in `rows` (the table's rows of the
// rock, in table order).
struct RockColumns {
  std::vector<std::size_t> rows;
  std::vector<double> w, rpm, rate, dist, rn;
  std::vector<int> test;
  std::vector<double> ln_w, ln_rpm, ln_rate, ln_dist;   // by Finish; NaN or -inf where <= 0
  std::vector<std::size_t> rate_usable, dist_usable;    // the positions each screen passed
  std::vector<Discarded> rate_screened, dist_screened;  // the rows it did not, and why
  bool some_dist = false;                               // any P_dist known at all

  void Add(const ObservationTable& t, std::size_t row, const FitSettings& s);
  // The columns of later rows of the same rock (gathered apart, each finished) after these.
  void Append(RockColumns&& later);
  // The logs, once every row is in.
  void Finish();
};

// Bit balling (section 5.3): within one test, R fell although W or N rose, compared with
// the last state before it that the fit keeps (so that an outlier before a good state does
// not make the good one look balled). `candidates` are positions in `c`, in table order;
// `outliers` and the reasons returned are by table row.
std::map<std::size_t, std::string> BitBalling(const ObservationTable& t,
                                              const RockColumns& c,
                                              const std::vector<std::size_t>& candidates,
                                              const std::map<std::size_t, std::string>& outliers,
                                              const FitSettings& s);

}  // namespace drillkit::regression
