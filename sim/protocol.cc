#include "sim/protocol.h"

#include <cmath>

#include "core/json_reader.h"
#include "core/limits.h"

namespace drillkit::sim {

const char* TestKindName(ProtocolTest::Kind kind) {
  switch (kind) {
    case ProtocolTest::Kind::kFeedSteps:
      return "feed_steps";
    case ProtocolTest::Kind::kSpeedSteps:
      return "speed_steps";
    case ProtocolTest::Kind::kRotaryStepsInAir:
      return "rotary_steps_in_air";
    case ProtocolTest::Kind::kFeedStepsNoRotation:
      return "feed_steps_no_rotation";
  }
  return "feed_steps";
}

Protocol ProtocolFromJson(const nlohmann::json& document, const std::string& file) {
  const JsonNode root(document, file);
  root.CheckSchema("protocol", 1);
  root.ExpectOnlyKeys({"schema", "name", "description", "sample_rate_hz", "start_depth_ft",
                       "drilling", "rock_margin_ft", "bailing_air_dies_at_s", "tests",
                       "end_depth_ft"});
  Protocol p;
  p.name = root.StringOr("name", "");
  if (const auto v = root.Find("sample_rate_hz")) {
    p.sample_rate_hz = v->NumberIn(1.0, 1000.0);
    const double steps = 1000.0 / p.sample_rate_hz;
    if (steps != std::round(steps)) {
      v->Fail("expected a rate that divides the plant's 1000 Hz step (1000, 500, 200, 100, ...)");
    }
  }
  if (const auto v = root.Find("start_depth_ft")) p.start_depth_ft = v->NumberIn(0.0, 1e4);
  if (const auto d = root.Find("drilling")) {
    d->ExpectOnlyKeys({"feed_psi", "rpm"});
    p.drilling_feed_psi = d->At("feed_psi").NumberInHalfOpen(0.0, 1e5);
    p.drilling_rpm = d->At("rpm").NumberInHalfOpen(0.0, 1e3);
  }
  if (const auto v = root.Find("end_depth_ft")) {
    p.end_depth_ft = v->NumberIn(0.0, 1e4);
    if (p.end_depth_ft <= p.start_depth_ft) {
      v->Fail("expected a depth below start_depth_ft (" + std::to_string(p.start_depth_ft) +
              " ft)");
    }
  }
  if (const auto v = root.Find("rock_margin_ft")) p.rock_margin_ft = v->NumberIn(0.0, 100.0);
  if (const auto v = root.Find("bailing_air_dies_at_s"))
    p.bailing_air_dies_at_s = v->NumberIn(0.0, kMaxRunSeconds);
  double states_s = 0.0;
  root.At("tests").ForEachElement([&](const JsonNode& node) {
    node.ExpectOnlyKeys({"kind", "rock", "rpm", "feed_psi", "steps", "state_s"});
    ProtocolTest t;
    t.kind = node.At("kind").Choice<ProtocolTest::Kind>(
        {{"feed_steps", ProtocolTest::Kind::kFeedSteps},
         {"speed_steps", ProtocolTest::Kind::kSpeedSteps},
         {"rotary_steps_in_air", ProtocolTest::Kind::kRotaryStepsInAir},
         {"feed_steps_no_rotation", ProtocolTest::Kind::kFeedStepsNoRotation}});
    t.rock = node.StringOr("rock", "");
    const bool needs_rpm = t.kind == ProtocolTest::Kind::kFeedSteps;
    const bool needs_feed = t.kind == ProtocolTest::Kind::kSpeedSteps;
    if (needs_rpm) t.rpm = node.At("rpm").NumberInHalfOpen(0.0, 1e3);
    if (needs_feed) t.feed_psi = node.At("feed_psi").NumberInHalfOpen(0.0, 1e5);
    if (!needs_rpm && node.Has("rpm")) node.At("rpm").Fail("expected no rpm for this kind of test");
    if (!needs_feed && node.Has("feed_psi")) {
      node.At("feed_psi").Fail("expected no feed_psi for this kind of test");
    }
    node.At("steps").ForEachElement(
        [&](const JsonNode& step) { t.steps.push_back(step.NumberIn(0.0, 1e5)); });
    if (t.steps.empty()) node.At("steps").Fail("expected at least one state");
    if (const auto v = node.Find("state_s")) t.state_s = v->NumberInHalfOpen(0.0, 3600.0);
    states_s += t.state_s * static_cast<double>(t.steps.size());
    if (states_s > kMaxRunSeconds) {
      node.Fail("expected the tests' states to last at most " + std::to_string(kMaxRunSeconds) +
                " s in all (drillkit's limit on one run)");
    }
    p.tests.push_back(t);
  });
  return p;
}

Protocol ReadProtocolFile(const std::string& path) {
  return ProtocolFromJson(ReadJsonFile(path), path);
}

}  // namespace drillkit::sim
