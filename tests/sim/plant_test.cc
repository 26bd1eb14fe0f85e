#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::sim {
namespace {

const model::DrillModel& Model() {
  static const model::DrillModel model =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  return model;
}

model::Strata OneRock(const std::string& rock) {
  return model::Strata({{0.0, 100.0, rock}});
}

// The steady state reached under constant W_ref and N_ref, from the model's equations:
// N = (N_ref - k (c0 + a W^b)) / (1 + k c1)   (eqs. 6.3, 4.15, 5.9, table 5.4)
// P_rot = c0 + c1 N + a W^b,  R = K W^x N^y   (eq. 5.2).
struct Steady {
  double speed_rpm, rot_psi, dist_psi, rate_ft_per_hr;
};
Steady SteadyFromEquations(const std::string& rock_id, double feed_psi, double rpm_ref) {
  const model::Rock& rock = Model().RockById(rock_id);
  const double k = Model().rotary_droop.rpm_per_psi;
  const double c0 = Model().rotation_friction.offset_psi;
  const double c1 = Model().rotation_friction.per_rpm_psi;
  const double dist =
      rock.disturbance_pressure->a * std::pow(feed_psi, rock.disturbance_pressure->b);
  const double n = (rpm_ref - k * (c0 + dist)) / (1.0 + k * c1);
  return {n, c0 + c1 * n + dist, dist,
          rock.penetration_rate.K * std::pow(feed_psi, rock.penetration_rate.x) *
              std::pow(n, rock.penetration_rate.y)};
}

class PlantSteadyState : public ::testing::TestWithParam<std::string> {};

TEST_P(PlantSteadyState, MatchesTheModelEquations) {
  const std::string rock = GetParam();
  const Plant plant(Model(), OneRock(rock), PlantSettings{});
  PlantState state = plant.Initial(10.0, 90.0, 0.0);
  const PlantInputs inputs{90.0, 1200.0};
  for (int k = 0; k < 10000; ++k) plant.Advance(state, inputs);  // 10 s: lags settled to e^-30
  const Steady expected = SteadyFromEquations(rock, 1200.0, 90.0);
  EXPECT_NEAR(state.feed_psi, 1200.0, 1e-6);
  EXPECT_NEAR(state.speed_rpm, expected.speed_rpm, 1e-6);
  EXPECT_NEAR(state.rot_psi, expected.rot_psi, 1e-6);
  EXPECT_NEAR(state.dist_psi, expected.dist_psi, 1e-6);
  EXPECT_NEAR(state.rate_ft_per_hr, expected.rate_ft_per_hr, 1e-8);
  // The 0.1 s measurement lags have settled too (error e^-100 of the last change).
  const Measurement m = plant.Measure(state);
  EXPECT_NEAR(m.rate_ft_per_hr, expected.rate_ft_per_hr, 1e-6);
  EXPECT_NEAR(m.rot_psi, expected.rot_psi, 1e-6);
  EXPECT_NEAR(m.rn_in_per_rev, expected.rate_ft_per_hr / (5.0 * expected.speed_rpm), 1e-9);
  // Depth grows at R: over one more second, R / 3600 ft to the trapezoid's exactness.
  const double depth_before = state.depth_ft;
  for (int k = 0; k < 1000; ++k) plant.Advance(state, inputs);
  EXPECT_NEAR(state.depth_ft - depth_before, expected.rate_ft_per_hr / 3600.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(EveryThesisRock,
                         PlantSteadyState,
                         ::testing::Values("bankston_fork_limestone",
                                           "sandy_shale",
                                           "anvil_rock_sandstone",
                                           "lawson_shale",
                                           "brereton_limestone"));

// Section 5.1: the relief valve caps P_rot, and the speed is the droop at the cap. The
// Delta Mine laws stay under 3500 psi within the 3000 psi feed limit, so this rig's valve
// is set to 3000 psi.
// A rock holding its penetration-rate law alone cannot be drilled in the simulator: the plant
// names it rather than run without its P_dist.
TEST(Plant, RefusesARateOnlyRockByName) {
  model::DrillModel model = Model();
  model.rocks.at("lawson_shale").disturbance_pressure.reset();
  try {
    const Plant plant(model, OneRock("lawson_shale"), PlantSettings{});
    FAIL() << "expected the rock to be refused";
  } catch (const Error& error) {
    EXPECT_NE(
        std::string(error.what()).find("\"lawson_shale\" holds its penetration-rate law alone"),
        std::string::npos);
  }
}

TEST(Plant, ReliefValveCapsRotationPressure) {
  model::DrillModel model = Model();
  model.rig.relief_valve_psi = 3000.0;
  const Plant plant(model, OneRock("lawson_shale"), PlantSettings{});
  PlantState state = plant.Initial(10.0, 120.0, 0.0);
  for (int k = 0; k < 5000; ++k) plant.Advance(state, {120.0, 3000.0});
  ASSERT_GT(SteadyFromEquations("lawson_shale", 3000.0, 120.0).rot_psi, 3000.0);
  EXPECT_DOUBLE_EQ(state.rot_psi, 3000.0);
  EXPECT_NEAR(state.speed_rpm, 120.0 - 0.005 * 3000.0, 1e-9);
}

// Where the Delta Mine laws reach the 3500 psi relief valve within the 3000 psi feed limit
// (docs/validation.md): Anvil Rock Sandstone at 125 rev/min above about 2510 psi of feed,
// Brereton Limestone at 3000 psi above 48 rev/min. The truth is eqs 4.15, 5.9 and 6.3
// solved in closed form (SteadyFromEquations); the plant at rest agrees on each side.
TEST(Plant, WhereTheDeltaMineLawsReachTheReliefValve) {
  const double relief = Model().rig.relief_valve_psi;
  ASSERT_EQ(relief, 3500.0);
  EXPECT_LT(SteadyFromEquations("anvil_rock_sandstone", 2500.0, 125.0).rot_psi, relief);
  EXPECT_GT(SteadyFromEquations("anvil_rock_sandstone", 2520.0, 125.0).rot_psi, relief);
  EXPECT_LT(SteadyFromEquations("brereton_limestone", 3000.0, 47.0).rot_psi, relief);
  EXPECT_GT(SteadyFromEquations("brereton_limestone", 3000.0, 49.0).rot_psi, relief);
  for (const std::string rock : {"bankston_fork_limestone", "lawson_shale", "sandy_shale"}) {
    EXPECT_LT(SteadyFromEquations(rock, 3000.0, 125.0).rot_psi, relief) << rock;
  }
  const Plant plant(Model(), OneRock("anvil_rock_sandstone"), PlantSettings{});
  EXPECT_LT(plant.Initial(10.0, 125.0, 2500.0).rot_psi, relief);
  EXPECT_DOUBLE_EQ(plant.Initial(10.0, 125.0, 2520.0).rot_psi, relief);
}

TEST(Plant, ActuatorsSaturateAtTheRigLimits) {
  const Plant plant(Model(), OneRock("sandy_shale"), PlantSettings{});
  PlantState state = plant.Initial(10.0, 200.0, 0.0);
  for (int k = 0; k < 10000; ++k) plant.Advance(state, {200.0, 9000.0});
  EXPECT_NEAR(state.feed_psi, 3000.0, 1e-6);  // rig.max_feed_psi
  // The rotary input saturates at 125 rev/min before the dynamics.
  const Steady expected = SteadyFromEquations("sandy_shale", 3000.0, 125.0);
  ASSERT_LT(expected.rot_psi, 3500.0);
  EXPECT_NEAR(state.speed_rpm, expected.speed_rpm, 1e-6);
}

TEST(Plant, MinimumFeedAndSpeedKeepRateAboveZero) {
  PlantSettings settings;
  settings.min_feed_psi = 5.0;
  settings.min_speed_rpm = 2.0;
  const Plant plant(Model(), OneRock("anvil_rock_sandstone"), settings);
  const PlantState state = plant.Initial(10.0, 0.0, 0.0);
  // Section 8.1: R = K Wmin^x Nmin^y, not 0.
  EXPECT_NEAR(state.rate_ft_per_hr, 0.029 * std::pow(5.0, 0.614) * std::pow(2.0, 1.028), 1e-12);
}

// Eq. 4.15's inertia term J/K_p dN/dt: while the rotary accelerates, P_rot carries
// J/K_p times the no-load acceleration on top of the static value; at rest it adds nothing.
TEST(Plant, InertiaTermAddsDuringAcceleration) {
  PlantSettings with_inertia;
  with_inertia.inertia_psi_per_rpm_per_s = 2.0;
  const Plant plain(Model(), OneRock("sandy_shale"), PlantSettings{});
  const Plant inertial(Model(), OneRock("sandy_shale"), with_inertia);
  PlantState a = plain.Initial(1.0, 60.0, 1000.0);
  PlantState b = inertial.Initial(1.0, 60.0, 1000.0);
  EXPECT_NEAR(a.rot_psi, b.rot_psi, 1e-9);
  // Step the speed set-point by 20 rev/min; 0.5 s later (0.3 s after the delay) the rotary
  // is accelerating hard.
  for (int k = 0; k < 500; ++k) {
    plain.Advance(a, {80.0, 1000.0});
    inertial.Advance(b, {80.0, 1000.0});
  }
  // Solving eqs. 4.15 and 6.3 with the inertia pressure I = J/K_p dN_no_load/dt shifts
  // P_rot by I / (1 + k c1) and N by -k times that. The rotary's second state is
  // dN_no_load/dt (C = [1 0]).
  const double k_droop = 0.005, c1 = 1.8443;
  const double inertia_psi = 2.0 * b.rotary.x[1];
  EXPECT_GT(inertia_psi, 20.0);
  EXPECT_NEAR(b.rot_psi - a.rot_psi, inertia_psi / (1.0 + k_droop * c1), 1e-9);
  EXPECT_NEAR(b.speed_rpm - a.speed_rpm, -k_droop * (b.rot_psi - a.rot_psi), 1e-9);
  for (int k = 0; k < 10000; ++k) {
    plain.Advance(a, {80.0, 1000.0});
    inertial.Advance(b, {80.0, 1000.0});
  }
  EXPECT_NEAR(a.rot_psi, b.rot_psi, 1e-6);
}

TEST(Plant, LayerFollowsDepth) {
  const Plant plant(Model(),
                    model::Strata({{0.0, 0.01, "sandy_shale"}, {0.01, 5.0, "lawson_shale"}}),
                    PlantSettings{});
  PlantState state = plant.Initial(0.0, 100.0, 1500.0);
  EXPECT_EQ(state.layer, 0u);
  for (int k = 0; k < 2000 && state.layer == 0; ++k) plant.Advance(state, {100.0, 1500.0});
  EXPECT_EQ(state.layer, 1u);
  EXPECT_GE(state.depth_ft, 0.01);
}

TEST(Plant, SeededNoiseIsDeterministic) {
  PlantSettings settings;
  settings.rate_noise_ft_per_hr = 5.0;
  settings.noise_seed = 7;
  const Plant plant(Model(), OneRock("sandy_shale"), settings);
  PlantState a = plant.Initial(1.0, 100.0, 1000.0);
  PlantState b = plant.Initial(1.0, 100.0, 1000.0);
  for (int k = 0; k < 100; ++k) {
    plant.Advance(a, {100.0, 1000.0});
    plant.Advance(b, {100.0, 1000.0});
  }
  EXPECT_EQ(a.measured_rate_ft_per_hr, b.measured_rate_ft_per_hr);
  EXPECT_NE(a.measured_rate_ft_per_hr, a.rate_ft_per_hr);
}

TEST(Plant, RejectsRocksTheModelLacks) {
  EXPECT_THROW(Plant(Model(), OneRock("granite"), PlantSettings{}), Error);
  PlantSettings bad;
  bad.step_s = 0.0;
  EXPECT_THROW(Plant(Model(), OneRock("sandy_shale"), bad), Error);
}

}  // namespace
}  // namespace drillkit::sim
