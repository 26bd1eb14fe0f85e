#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace drillkit::sim {

// One test of table 4.1: a sequence of states, each holding its set-points for a while.
struct ProtocolTest {
  enum class Kind {
    kFeedSteps,            // W stepped at constant N, drilling (table 4.1 B)
    kSpeedSteps,           // N stepped at constant W, drilling (table 4.1 A)
    kRotaryStepsInAir,     // N stepped with the bit clear of the rock (table 4.1 A1)
    kFeedStepsNoRotation,  // W stepped against the rock, no rotation (table 4.1 B1)
  };
  Kind kind = Kind::kFeedSteps;
  std::string rock;           // drill normally until the bit is in this rock ("" : where it is)
  double rpm = 0.0;           // the held N (feed and no-rotation tests use 0 for the latter)
  double feed_psi = 0.0;      // the held W
  std::vector<double> steps;  // the stepped set-point, state by state
  double state_s = 30.0;      // section 5.1
};
const char* TestKindName(ProtocolTest::Kind kind);

// `drillkit.protocol/1`: the test sequence a synthetic field log follows.
struct Protocol {
  std::string name;
  double sample_rate_hz = 100.0;      // of the recording
  double start_depth_ft = 0.0;        // the bit starts on bottom here
  double drilling_feed_psi = 1200.0;  // normal drilling between tests
  double drilling_rpm = 80.0;
  double rock_margin_ft = 0.3;          // a test starts this far inside its rock
  double bailing_air_dies_at_s = -1.0;  // the bailing air transducer dies here (< 0: never)
  // After the tests the rig drills normally until the bit reaches this depth (< 0: 5 s more),
  // as in a production hole.
  double end_depth_ft = -1.0;
  std::vector<ProtocolTest> tests;
};

// Errors are drillkit::InputError naming `file` and the JSON path.
Protocol ProtocolFromJson(const nlohmann::json& document, const std::string& file);
Protocol ReadProtocolFile(const std::string& path);

}  // namespace drillkit::sim
