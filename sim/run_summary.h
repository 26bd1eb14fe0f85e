#pragma once

#include <string>
#include <vector>

#include "sim/simulation.h"

namespace drillkit::sim {

// How the feed pressure behaves once a layer's transient is over.
enum class Oscillation {
  kNone,       // peak-to-peak below the threshold: settled
  kDecaying,   // above it, and the later half swings less than the earlier half
  kSustained,  // above it, both halves alike (a limit cycle)
  kGrowing,    // above it, the later half swings more
};
const char* OscillationName(Oscillation oscillation);

// A layer is judged on its time after the first `transient_fraction`, split into thirds:
// the settled values are the last third's means. The feed's swing is the mean peak-to-peak
// of consecutive `window_s` windows in a third (a third shorter than a window is one
// window); the last third's swing says whether the loop still oscillates, and the last
// third's against the first's says whether the oscillation grows or decays.
struct SummarySettings {
  double transient_fraction = 0.1;
  double window_s = 2.0;
  double steady_feed_ptp_psi = 50.0;  // last-third peak-to-peak under this: settled
  double growth_ratio = 1.25;         // last/first third peak-to-peak above this: growing
  double decay_ratio = 0.8;           // below this: decaying; between: sustained

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

struct LayerSummary {
  std::string rock_id;
  double top_ft = 0.0;
  double bottom_ft = 0.0;
  double enter_time_s = 0.0;
  double exit_time_s = 0.0;
  double peak_rn_in_per_rev = 0.0;
  double peak_rn_depth_ft = 0.0;
  double settled_rn_in_per_rev = 0.0;  // means over the last third
  double settled_feed_psi = 0.0;
  double settled_rot_psi = 0.0;
  double feed_ptp_psi = 0.0;        // the feed's swing over the last third, psi
  double first_feed_ptp_psi = 0.0;  // and over the first third after the transient
  double prot_mode_fraction = 0.0;  // of the last third spent regulating P_rot
  Oscillation oscillation = Oscillation::kNone;
};

struct RunSummary {
  bool reached_stop_depth = false;
  double end_time_s = 0.0;
  double end_depth_ft = 0.0;
  std::vector<ModeSwitch> switches;
  std::vector<RockChange> rock_changes;  // with rock_source recognized
  std::vector<LayerSummary> layers;      // the layers the run entered, top down
};

RunSummary Summarize(const SimulationResult& result,
                     const model::Strata& strata,
                     const SummarySettings& settings = {});

}  // namespace drillkit::sim
