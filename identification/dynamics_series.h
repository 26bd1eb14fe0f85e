#pragma once

#include <memory>
#include <string>
#include <vector>

#include "acquisition/recording.h"
#include "filters/multichannel_decimator.h"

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

// The series made block by block from a reader another stage reads too (the analysis
// series), so that a log is read once for both.
class DynamicsSeriesBuilder {
 public:
  // Throws drillkit::InputError naming the recording when its rate is not a whole multiple
  // (2 or more) of 200 Hz or it is depth-indexed, and naming `map_path` when the reader has
  // no rotary speed or feed pressure.
  DynamicsSeriesBuilder(const acquisition::RecordingReader& reader, const std::string& map_path);

  void Add(const acquisition::Block& block);
  DynamicsSeries Finish();

 private:
  DynamicsSeries series_;
  std::vector<std::vector<double> DynamicsSeries::*> outputs_;  // the series' column of each
  std::unique_ptr<filters::MultichannelDecimator> decimator_;
  std::vector<std::vector<double>> decimated_;
};

// The series of a recording file, read through `map_path` (health not watched).
DynamicsSeries DeriveDynamicsSeries(const std::string& recording_path, const std::string& map_path);

}  // namespace drillkit::identification
