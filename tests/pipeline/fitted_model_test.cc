// The model built from fits and a base: each quantity the fits determined in place of the
// base's, in closed form, and every other one named as from the base.
#include "pipeline/fitted_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using testing::SourcePath;

regression::LawFit Law(std::vector<std::pair<std::string, double>> values) {
  regression::LawFit f;
  f.form = "by hand";
  for (const auto& [name, value] : values) f.parameters.push_back({name, value, 0.0, 0.0, 0.0});
  f.r2 = 0.99;
  f.observations = 12;
  return f;
}

regression::SteadyStateFits SandyShaleFits() {
  regression::SteadyStateFits fits;
  regression::RockFits rock;
  rock.rock = "sandy_shale";
  rock.rate = Law({{"ln_K", -6.0}, {"x", 1.2}, {"y", 0.8}});
  rock.rate.smearing = 1.01;
  rock.disturbance = Law({{"ln_a", 1.5}, {"b", 0.9}});
  rock.warren_torque.skipped = "too few observations";
  fits.rocks.push_back(rock);
  fits.droop = Law({{"k", 0.004}});
  return fits;
}

ModelBuildSettings Settings() {
  ModelBuildSettings s;
  s.base_path = SourcePath("samples/models/delta-mine-1990.json");
  s.output_path = "fitted.json";
  return s;
}

model::DrillModel Base() {
  return model::ReadModelFile(Settings().base_path);
}

// K = exp(ln K) (eq 5.2; times the smearing factor only when asked), a = exp(ln a); the
// base's other rocks kept and named.
TEST(BuildModel, TheFittedRockReplacesTheBasesAndTheRestAreNamed) {
  const regression::SteadyStateFits fits = SandyShaleFits();
  const FittedModel plain = BuildModel(Base(), fits, {}, {}, Settings());
  const model::Rock& rock = plain.model.rocks.at("sandy_shale");
  EXPECT_DOUBLE_EQ(rock.penetration_rate.K, std::exp(-6.0));
  EXPECT_DOUBLE_EQ(rock.penetration_rate.x, 1.2);
  EXPECT_DOUBLE_EQ(rock.penetration_rate.y, 0.8);
  ASSERT_TRUE(rock.disturbance_pressure);
  EXPECT_DOUBLE_EQ(rock.disturbance_pressure->a, std::exp(1.5));
  EXPECT_FALSE(rock.warren);
  EXPECT_THAT(plain.from_base, Contains("rock lawson_shale"));
  EXPECT_THAT(plain.from_base, Contains("rotation_friction"));
  EXPECT_THAT(plain.from_base, Contains("feed actuator"));
  ModelBuildSettings smeared = Settings();
  smeared.smearing = true;
  EXPECT_DOUBLE_EQ(
      BuildModel(Base(), fits, {}, {}, smeared).model.rocks.at("sandy_shale").penetration_rate.K,
      1.01 * std::exp(-6.0));
}

// The rotary actuator fitted in air holds the droop and the friction line: its own gain is
// the fitted one times (1 + k c1) (eqs 6.3, 5.9).
TEST(BuildModel, TheRotaryGainHasTheDroopTakenOut) {
  ObservedLogs observed;
  observed.friction_fit = regression::FrictionFit{{320.0, 1.9, {}}, 1.0, 0.01};
  IdentifiedActuators actuators;
  actuators.rotary = identification::ActuatorFit{};
  actuators.rotary->parameters = {
      {"wn_rad_per_s", 4.6, 0.0}, {"zeta", 0.7, 0.0}, {"delay_s", 0.21, 0.0}, {"gain", 0.99, 0.0}};
  const FittedModel built = BuildModel(Base(), SandyShaleFits(), observed, actuators, Settings());
  EXPECT_DOUBLE_EQ(built.model.rotation_friction.per_rpm_psi, 1.9);
  EXPECT_DOUBLE_EQ(built.model.rotary_droop.rpm_per_psi, 0.004);
  EXPECT_DOUBLE_EQ(built.model.rotary_actuator.gain, 0.99 * (1.0 + 0.004 * 1.9));
  EXPECT_DOUBLE_EQ(built.model.rotary_actuator.wn_rad_per_s, 4.6);
}

// A base in the other W keeps none of its rocks; a rock of the strata never observed and
// not in the base is named as not written.
TEST(BuildModel, ABaseInTheOtherWKeepsNoRock) {
  ObservedLogs observed;
  observed.table.quantities.w = acquisition::Quantity::kWeightOnBit;
  ModelBuildSettings s = Settings();
  s.strata_rocks = {"sandy_shale", "granite"};
  const FittedModel built = BuildModel(Base(), SandyShaleFits(), observed, {}, s);
  EXPECT_EQ(built.model.w_quantity, model::WQuantity::kWeightOnBit);
  EXPECT_EQ(built.model.rocks.size(), 1u);
  EXPECT_THAT(built.not_written,
              ElementsAre("granite (no observation of it in the logs, none in the base)"));
}

TEST(BuildModel, NoRockLawIsNoModel) {
  regression::SteadyStateFits fits = SandyShaleFits();
  fits.rocks[0].rate.skipped = "too few observations";
  ObservedLogs observed;
  observed.table.quantities.w = acquisition::Quantity::kWeightOnBit;
  try {
    BuildModel(Base(), fits, observed, {}, Settings());
    FAIL() << "expected a NoResultError";
  } catch (const NoResultError& e) {
    EXPECT_STREQ(e.what(),
                 "fitted.json: not written: no rock's penetration-rate law could be fitted, and "
                 "the base has none in this W: sandy_shale (its penetration-rate law: too few "
                 "observations)");
  }
}

}  // namespace
}  // namespace drillkit::pipeline
