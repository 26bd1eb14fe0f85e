#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "sim/protocol.h"

namespace drillkit::sim {

// What the field instruments would see at one recording instant, in physical units.
struct FieldFrame {
  double time_s = 0.0;
  double feed_psi = 0.0;        // W
  double rot_psi = 0.0;         // P_rot
  double rpm = 0.0;             // N
  double head_travel_ft = 0.0;  // motor head travel down the mast, ripple included
  double rpm_setpoint = 0.0;
  double feed_setpoint_psi = 0.0;
  double vibration_axial_g = 0.0;
  double vibration_transverse_g = 0.0;
  double vibration_longitudinal_g = 0.0;
  double bailing_air_psi = 0.0;
  bool bailing_air_dead = false;  // the transducer has died: its output is frozen
};

// The exact schedule the log followed: what a test of segmentation and fitting checks
// against.
struct StateTruth {
  int test = 0;  // index into the protocol's tests
  ProtocolTest::Kind kind = ProtocolTest::Kind::kFeedSteps;
  std::string rock;  // at the state's end
  double start_s = 0.0;
  double end_s = 0.0;
  double feed_setpoint_psi = 0.0;
  double rpm_setpoint = 0.0;
  bool bit_on_rock = true;
  // The plant at the state's end (steady by then: 30 s against sub-second dynamics).
  double feed_psi = 0.0;
  double rpm = 0.0;
  double rot_psi = 0.0;
  double dist_psi = 0.0;
  double rate_ft_per_hr = 0.0;
  double depth_ft = 0.0;
};

struct RodChangeTruth {
  double start_s = 0.0;
  double end_s = 0.0;
  double hole_depth_ft = 0.0;
  int rods_after = 0;
};

struct SynthTruth {
  std::vector<StateTruth> states;
  std::vector<RodChangeTruth> rod_changes;
  std::vector<std::string> skipped;  // states left out, with the reason
  int initial_rods = 1;
  double deck_height_ft = 0.0;
  double duration_s = 0.0;
  double end_depth_ft = 0.0;
};

struct SynthSettings {
  double deck_height_ft = 3.0;               // bit above the collar, head at top, one rod
  double head_speed_ft_per_s = 1.0;          // travel speed off bottom (rod changes, lifts)
  double rod_change_pause_s = 10.0;          // connecting the new rod at the top
  double lift_ft = 1.0;                      // how far the bit is lifted for tests in air
  double ripple_ft = 0.02;                   // head ripple from bit bounce: three cones per turn
  double vibration_g_per_kpsi_rpm100 = 0.3;  // vibration scale: 0.3 g at W 1000 psi, N 100
  double vibration_corner_hz = 15.0;         // the accelerometers see nothing below ~10 Hz
  double bailing_air_psi = 45.0;
  double bailing_air_noise_psi = 1.5;
  std::uint64_t seed = 1;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// Drives the plant (not the controller) through `protocol` and hands every recording
// instant to `sink`: normal drilling between tests, each test run in its rock, states of
// `state_s` at the set-points, a test stopped when its next state would open the relief
// valve, rod changes whenever the head reaches the bottom of its travel (one rod length).
// Deterministic for a seed. Throws drillkit::Error when a test's rock is not below the bit.
SynthTruth Synthesize(const model::DrillModel& model,
                      const model::Strata& strata,
                      const Protocol& protocol,
                      const SynthSettings& settings,
                      const std::function<void(const FieldFrame&)>& sink);

}  // namespace drillkit::sim
