#include "sim/scenario_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/json_reader.h"
#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::sim {
namespace {

using ::testing::HasSubstr;

const std::string kFig83 = testing::SourcePath("samples/scenarios/fig8-3.json");

TEST(ScenarioFile, Fig83HoldsTheSection82Settings) {
  const Scenario s = ReadScenarioFile(kFig83);
  EXPECT_EQ(s.name, "fig8-3");
  EXPECT_EQ(s.strata.layers().size(), 5u);
  EXPECT_DOUBLE_EQ(s.schedule.RpmAt(0.0, 0.0), 130.0);
  EXPECT_DOUBLE_EQ(s.controller.rn_preset_in_per_rev, 0.5);
  EXPECT_DOUBLE_EQ(s.controller.rn_hysteresis_in_per_rev, 0.1);
  EXPECT_DOUBLE_EQ(s.controller.rot_max_psi, 3200.0);
  EXPECT_DOUBLE_EQ(s.controller.rot_preset_psi, 2800.0);
  EXPECT_DOUBLE_EQ(s.controller.feed_max_psi, 3000.0);
  EXPECT_DOUBLE_EQ(s.controller.rn_loop.kp, 4000.0);
  EXPECT_DOUBLE_EQ(s.controller.rn_loop.ki, 500.0);
  EXPECT_DOUBLE_EQ(s.controller.rn_loop.kv, 50.0);
  EXPECT_DOUBLE_EQ(s.controller.rot_loop.kp, 0.05);
  EXPECT_DOUBLE_EQ(s.controller.rot_loop.ki, 0.1);
  EXPECT_DOUBLE_EQ(s.controller.rot_loop.kv, 0.0);
  EXPECT_DOUBLE_EQ(*s.stop_depth_ft, 5.0);
}

TEST(ScenarioFile, SpeedStepsByDepthAndTime) {
  const Scenario s = ReadScenarioFile(testing::SourcePath("samples/scenarios/fig8-5.json"));
  EXPECT_DOUBLE_EQ(s.schedule.RpmAt(10.0, 1.0), 130.0);
  EXPECT_DOUBLE_EQ(s.schedule.RpmAt(10.0, 1.5), 30.0);
  EXPECT_DOUBLE_EQ(s.schedule.RpmAt(10.0, 2.5), 130.0);
  EXPECT_DOUBLE_EQ(s.schedule.RpmAt(10.0, 3.5), 45.0);
  EXPECT_DOUBLE_EQ(s.schedule.RpmAt(10.0, 4.5), 130.0);
  const OperatorSchedule timed(100.0, {{5.0, std::nullopt, 60.0}});
  EXPECT_DOUBLE_EQ(timed.RpmAt(4.9, 0.0), 100.0);
  EXPECT_DOUBLE_EQ(timed.RpmAt(5.0, 0.0), 60.0);
}

class BadScenario : public ::testing::Test {
 protected:
  nlohmann::json Fig83() const {
    auto doc = ReadJsonFile(kFig83);
    doc["strata"] = testing::SourcePath("samples/strata/chapter8-five-layers.json");
    return doc;
  }
  std::string ErrorOf(const nlohmann::json& doc) const {
    const std::string path = dir_.Write("s.json", doc.dump());
    const model::DrillModel model =
        model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
    try {
      ReadScenarioForModel(path, model);
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos);
      return std::string(error.what()).substr(path.size() + 2);
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }
  testing::TempDir dir_;
};

TEST_F(BadScenario, UnknownRock) {
  auto doc = Fig83();
  doc["strata"] = {{"schema", "drillkit.strata/1"},
                   {"layers", {{{"top_ft", 0}, {"bottom_ft", 5}, {"rock", "granite"}}}}};
  EXPECT_EQ(ErrorOf(doc),
            "strata layers[0].rock: unknown rock id \"granite\" (the model has no such rock)");
}

TEST_F(BadScenario, GapInInlineStrata) {
  auto doc = Fig83();
  doc["strata"] = {{"schema", "drillkit.strata/1"},
                   {"layers",
                    {{{"top_ft", 0}, {"bottom_ft", 1}, {"rock", "sandy_shale"}},
                     {{"top_ft", 2}, {"bottom_ft", 5}, {"rock", "lawson_shale"}}}}};
  const std::string path = dir_.Write("gap.json", doc.dump());
  try {
    ReadScenarioFile(path);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("layers[1]: gap above this layer"));
  }
}

TEST_F(BadScenario, StopDepthAboveStart) {
  auto doc = Fig83();
  doc["start_depth_ft"] = 2.0;
  doc["stop"]["depth_ft"] = 1.5;
  EXPECT_THAT(ErrorOf(doc),
              HasSubstr("stop.depth_ft: expected a stop depth below the start depth"));
}

TEST_F(BadScenario, StopDepthBelowStrata) {
  auto doc = Fig83();
  doc["stop"]["depth_ft"] = 9.0;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("stop.depth_ft: expected a stop depth within the strata"));
}

TEST_F(BadScenario, NegativeGain) {
  auto doc = Fig83();
  doc["controller"]["rn_loop"]["ki"] = -500;
  EXPECT_EQ(ErrorOf(doc), "controller.rn_loop.ki: expected a number from 0 to 1e+09, got -500");
}

TEST_F(BadScenario, NonFiniteGain) {
  auto doc = Fig83();
  doc["controller"]["rot_loop"]["kp"] = "inf";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.rot_loop.kp: expected a finite number"));
}

TEST_F(BadScenario, StepThatDoesNotDivideThePeriod) {
  auto doc = Fig83();
  doc["plant"]["step_s"] = 0.003;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("does not divide the controller period"));
}

TEST_F(BadScenario, UnknownEnumValues) {
  auto doc = Fig83();
  doc["plant"]["delay"] = "pade7";
  EXPECT_EQ(ErrorOf(doc), "plant.delay: expected \"exact\" or \"pade4\", got \"pade7\"");
  doc = Fig83();
  doc["controller"]["integral_gain"] = "per_minute";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.integral_gain: expected \"per_second\""));
}

TEST_F(BadScenario, ControllerKindAndItsSettings) {
  auto doc = Fig83();
  doc["controller"]["kind"] = "fuzzy";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.kind: expected \"thesis\""));
  doc = Fig83();
  doc["controller"]["schedule"] = {{"min_scale", 2.0}};
  EXPECT_EQ(ErrorOf(doc), "controller.schedule.min_scale: expected a value in (0, 1]");
  doc = Fig83();
  doc["controller"]["adaptive"] = {{"forgetting", 1.5}};
  EXPECT_EQ(ErrorOf(doc), "controller.adaptive.forgetting: expected a factor in (0, 1]");
  doc = Fig83();
  doc["controller"]["feed_forward"] = {{"lead_s", 1.0}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.feed_forward.enabled: required key is missing"));
  doc = Fig83();
  doc["controller"]["schedule"] = {{"gain", 1.0}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.schedule.gain: unknown key"));
  doc = Fig83();
  doc["controller"]["rock_source"] = "psychic";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.rock_source: expected \"strata\""));
  doc = Fig83();
  doc["controller"]["recognition"] = {{"unknown_prior", 1.0}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.recognition.unknown_prior: expected"));
  doc = Fig83();
  doc["controller"]["recognition"] = {{"mean_layer", 5.0}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("controller.recognition.mean_layer: unknown key"));
}

TEST_F(BadScenario, UnknownRockInTheKnownStrata) {
  auto doc = Fig83();
  // A recognised column's rock the model lacks is allowed in the believed column only.
  doc["known_strata"] = {{"schema", "drillkit.strata/1"},
                         {"layers",
                          {{{"top_ft", 0}, {"bottom_ft", 2}, {"rock", "sandy_shale"}},
                           {{"top_ft", 2}, {"bottom_ft", 5}, {"rock", "unknown"}}}}};
  EXPECT_NO_THROW(ReadScenarioForModel(
      dir_.Write("known.json", doc.dump()),
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"))));
  doc = Fig83();
  doc["strata"] = {{"schema", "drillkit.strata/1"},
                   {"layers", {{{"top_ft", 0}, {"bottom_ft", 5}, {"rock", "unknown"}}}}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("strata layers[0].rock: unknown rock id \"unknown\""));
  doc = Fig83();
  doc["known_strata"] = {{"schema", "drillkit.strata/1"},
                         {"layers", {{{"top_ft", 0}, {"bottom_ft", 5}, {"rock", "granite"}}}}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("known_strata layers[0].rock: unknown rock id \"granite\""));
  doc = Fig83();
  doc["controller"]["feed_forward"] = {{"enabled", true}, {"depth_margin_ft", -0.1}};
  EXPECT_THAT(
      ErrorOf(doc),
      HasSubstr("controller.feed_forward.depth_margin_ft: expected a number from 0 to 100"));
}

TEST(ScenarioFile, ReadsTheScheduledControllersSettings) {
  auto doc = ReadJsonFile(kFig83);
  doc["strata"] = testing::SourcePath("samples/strata/chapter8-five-layers.json");
  doc["controller"]["kind"] = "adaptive";
  doc["controller"]["schedule"] = {
      {"reference_gain_in_per_rev_per_psi", 3e-4}, {"rock_known", false}, {"max_scale", 5.0}};
  doc["controller"]["adaptive"] = {{"forgetting", 0.95}};
  doc["controller"]["feed_forward"] = {
      {"enabled", true}, {"lead_s", 1.2}, {"depth_margin_ft", 0.05}};
  doc["known_strata"] = testing::SourcePath("samples/strata/chapter8-five-layers.json");
  const Scenario s = ScenarioFromJson(doc, "inline.json");
  EXPECT_EQ(s.controller.kind, ControllerKind::kAdaptive);
  EXPECT_DOUBLE_EQ(s.controller.schedule.reference_gain_in_per_rev_per_psi, 3e-4);
  EXPECT_FALSE(s.controller.schedule.rock_known);
  EXPECT_DOUBLE_EQ(s.controller.schedule.max_scale, 5.0);
  EXPECT_DOUBLE_EQ(s.controller.adaptive.forgetting, 0.95);
  EXPECT_TRUE(s.controller.feed_forward.enabled);
  EXPECT_DOUBLE_EQ(s.controller.feed_forward.lead_s, 1.2);
  EXPECT_DOUBLE_EQ(s.controller.feed_forward.depth_margin_ft, 0.05);
  ASSERT_TRUE(s.known_strata.has_value());
  EXPECT_EQ(s.known_strata->layers().size(), 5u);
}

TEST_F(BadScenario, SpeedStepNeedsOneTrigger) {
  auto doc = Fig83();
  doc["operator"]["rpm_steps"] = {{{"rpm", 30}}};
  EXPECT_EQ(ErrorOf(doc),
            "operator.rpm_steps[0]: expected exactly one of at_time_s and at_depth_ft");
}

TEST_F(BadScenario, MissingStrataFile) {
  auto doc = Fig83();
  doc["strata"] = "no-such-strata.json";
  const std::string path = dir_.Write("missing.json", doc.dump());
  try {
    ReadScenarioFile(path);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no-such-strata.json: no such file"));
  }
}

}  // namespace
}  // namespace drillkit::sim
