#pragma once

#include <string>
#include <vector>

namespace drillkit::identification {

// The 200 Hz dynamics series of section 6.2: the 1 kHz recording's rotary speed, feed
// pressure and their set-points through the 4th-order Butterworth at 50 Hz and decimated by
// 5. The set-points go through the same filter as the responses, so a fitted delay between
// them is the plant's alone: the filter's own delay cancels.
struct DynamicsSeries {
  double rate_hz = 200.0;
  std::vector<double> rpm, feed_psi;
  std::vector<double> rpm_setpoint, feed_setpoint_psi;  // empty when the map has none
  std::string filters;                                  // what was applied, for reports
};

// Throws drillkit::InputError naming the recording when its rate is not a whole multiple
// (2 or more) of 200 Hz, or the map lacks rotary speed or feed pressure.
DynamicsSeries DeriveDynamicsSeries(const std::string& recording_path, const std::string& map_path);

}  // namespace drillkit::identification
