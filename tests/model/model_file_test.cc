#include "model/model_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::model {
namespace {

using ::testing::HasSubstr;

const std::string kSampleModel = testing::SourcePath("samples/models/delta-mine-1990.json");

// One row of tables 5.1, 5.3 and 5.4 as printed in the thesis.
struct ThesisRock {
  const char* id;
  double K, x, y, rate_r2, rate_discarded_percent;  // table 5.1
  double K1, K2, warren_r2;                         // table 5.3
  double a, b, dist_r2, dist_discarded_percent;     // table 5.4
};

constexpr ThesisRock kThesisRocks[] = {
    {"bankston_fork_limestone", 0.001178, 0.9, 1.085, 0.950, 27.12, 1.443, -0.6364, 0.26, 5.046,
     0.791, 0.93, 0.0},
    {"anvil_rock_sandstone", 0.029, 0.614, 1.028, 0.894, 29.16, 2.3376, -1.1594, 0.44, 11.756,
     0.707, 0.95, 6.25},
    {"lawson_shale", 0.335, 0.5053, 0.6796, 0.933, 13.15, 3.3326, -2.5254, 0.54, 16.418, 0.645,
     0.96, 7.14},
    {"sandy_shale", 0.49012, 0.4889, 0.6191, 0.864, 36.67, 2.8638, -1.6986, 0.47, 14.525, 0.664,
     0.97, 1.67},
    {"brereton_limestone", 0.0004696, 1.08, 0.982, 0.969, 20.73, 0.9837, 0.4108, 0.21, 6.098, 0.779,
     0.81, 8.53},
};

// The sample is a transcription: every value must equal the printed one exactly (to the
// double nearest the decimal), so the comparison is EXPECT_DOUBLE_EQ (4 ulps).
TEST(DeltaMineModel, EveryCoefficientMatchesTheThesisTables) {
  const DrillModel model = ReadModelFile(kSampleModel);
  ASSERT_EQ(model.rocks.size(), 5u);
  for (const ThesisRock& t : kThesisRocks) {
    SCOPED_TRACE(t.id);
    const Rock& rock = model.RockById(t.id);
    EXPECT_DOUBLE_EQ(rock.penetration_rate.K, t.K);
    EXPECT_DOUBLE_EQ(rock.penetration_rate.x, t.x);
    EXPECT_DOUBLE_EQ(rock.penetration_rate.y, t.y);
    EXPECT_DOUBLE_EQ(*rock.penetration_rate.fit.r2, t.rate_r2);
    EXPECT_DOUBLE_EQ(*rock.penetration_rate.fit.discarded_fraction,
                     t.rate_discarded_percent / 100.0);
    ASSERT_TRUE(rock.warren.has_value());
    EXPECT_DOUBLE_EQ(rock.warren->K1, t.K1);
    EXPECT_DOUBLE_EQ(rock.warren->K2, t.K2);
    EXPECT_DOUBLE_EQ(*rock.warren->fit.r2, t.warren_r2);
    EXPECT_DOUBLE_EQ(rock.disturbance_pressure->a, t.a);
    EXPECT_DOUBLE_EQ(rock.disturbance_pressure->b, t.b);
    EXPECT_DOUBLE_EQ(*rock.disturbance_pressure->fit.r2, t.dist_r2);
    EXPECT_DOUBLE_EQ(*rock.disturbance_pressure->fit.discarded_fraction,
                     t.dist_discarded_percent / 100.0);
  }
}

TEST(DeltaMineModel, MachineConstantsMatchEquations59To64) {
  const DrillModel model = ReadModelFile(kSampleModel);
  EXPECT_DOUBLE_EQ(model.rotation_friction.offset_psi, 325.0);    // eq 5.9
  EXPECT_DOUBLE_EQ(model.rotation_friction.per_rpm_psi, 1.8443);  // eq 5.9
  EXPECT_DOUBLE_EQ(model.rotary_droop.rpm_per_psi, 0.005);        // eq 6.3
  EXPECT_DOUBLE_EQ(model.rotary_actuator.wn_rad_per_s, 4.7);      // eq 6.2
  EXPECT_DOUBLE_EQ(model.rotary_actuator.zeta, 0.65);             // eq 6.2
  EXPECT_DOUBLE_EQ(model.rotary_actuator.delay_s, 0.2);           // eq 6.2
  EXPECT_DOUBLE_EQ(model.rotary_actuator.gain, 1.0);              // eq 6.2
  EXPECT_DOUBLE_EQ(model.feed_actuator.tau_s, 0.3);               // eq 6.4
  EXPECT_DOUBLE_EQ(model.feed_actuator.delay_s, 0.2);             // eq 6.4
  EXPECT_DOUBLE_EQ(model.feed_actuator.gain, 1.0);                // eq 6.4
  EXPECT_DOUBLE_EQ(model.rig.bit_diameter_in, 12.25);             // section 4.5
  EXPECT_DOUBLE_EQ(model.rig.longest_insert_in, 0.5);             // section 5.4
  EXPECT_DOUBLE_EQ(model.rig.rod_length_ft, 35.0);                // section 4.5
  EXPECT_DOUBLE_EQ(model.rig.rotary_speed_limit_rpm, 125.0);      // section 4.5
  EXPECT_DOUBLE_EQ(model.rig.relief_valve_psi, 3500.0);           // section 5.1
  // eq 6.2 prints the denominator as s^2 + 6.11 s + 22.09: 2 zeta wn and wn^2.
  EXPECT_NEAR(2.0 * model.rotary_actuator.zeta * model.rotary_actuator.wn_rad_per_s, 6.11, 1e-9);
  EXPECT_NEAR(std::pow(model.rotary_actuator.wn_rad_per_s, 2), 22.09, 1e-9);
}

// Table 5.2 is table 5.1 divided by 5 N: its printed coefficients must follow from ours to
// the 2-4 significant digits the thesis printed them with.
TEST(DeltaMineModel, PenetrationPerRevolutionReproducesTable52) {
  const DrillModel model = ReadModelFile(kSampleModel);
  struct Row {
    const char* id;
    double coefficient;
    double n_exponent;
  };
  const Row table52[] = {{"bankston_fork_limestone", 2.35e-4, 0.085},
                         {"anvil_rock_sandstone", 0.0058, 0.028},
                         {"lawson_shale", 0.067, -0.3204},
                         {"sandy_shale", 0.098, -0.3809},
                         {"brereton_limestone", 9.392e-5, -0.018}};
  for (const Row& row : table52) {
    SCOPED_TRACE(row.id);
    const auto& law = model.RockById(row.id).penetration_rate;
    EXPECT_NEAR(law.K / 5.0, row.coefficient, 0.005 * row.coefficient);
    EXPECT_NEAR(law.y - 1.0, row.n_exponent, 1e-12);
  }
}

TEST(DrillModelLaws, EvaluateTheirEquations) {
  const DrillModel model = ReadModelFile(kSampleModel);
  const Rock& sandy = model.RockById("sandy_shale");
  // R = 0.49012 * 1000^0.4889 * 60^0.6191, computed independently.
  EXPECT_NEAR(sandy.penetration_rate.RateFtPerHr(1000.0, 60.0),
              0.49012 * std::exp(0.4889 * std::log(1000.0) + 0.6191 * std::log(60.0)), 1e-12);
  EXPECT_NEAR(sandy.disturbance_pressure->DistPsi(1000.0), 14.525 * std::pow(1000.0, 0.664), 1e-9);
  EXPECT_NEAR(sandy.warren->DistPsi(1000.0, 0.25), (2.8638 - 1.6986 * 0.5) * 1000.0, 1e-9);
  EXPECT_NEAR(model.rotation_friction.RotPsi(100.0), 325.0 + 184.43, 1e-12);
  EXPECT_EQ(DisplayName("sandy_shale", Rock{}), "Sandy Shale");
  EXPECT_EQ(DisplayName("sandy_shale", sandy), "Sandy Shale");
  EXPECT_THROW(model.RockById("granite"), Error);
}

TEST(ModelFile, WriteThenReadGivesTheSameModel) {
  const DrillModel original = ReadModelFile(kSampleModel);
  const testing::TempDir dir;
  const std::string path = (dir.path() / "copy.json").string();
  WriteModelFile(path, original);
  const DrillModel copy = ReadModelFile(path);
  EXPECT_EQ(ModelToJson(copy), ModelToJson(original));
  EXPECT_EQ(copy.provenance.source, original.provenance.source);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"copy.json"});
}

// Bad input: each case edits the sample and expects one InputError naming the file, the
// JSON path and what was expected.
class BadModel : public ::testing::Test {
 protected:
  nlohmann::json Sample() const { return ReadJsonFile(kSampleModel); }

  std::string ErrorOf(const nlohmann::json& document) const {
    const std::string path = dir_.Write("bad.json", document.dump(2));
    try {
      ReadModelFile(path);
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), path);
      return std::string(error.what()).substr(path.size() + 2);
    }
    ADD_FAILURE() << "no InputError";
    return "";
  }

  testing::TempDir dir_;
};

TEST_F(BadModel, NotJson) {
  const std::string path = dir_.Write("bad.json", "{\"schema\": \"drillkit.model/1\",\n oops}");
  try {
    ReadModelFile(path);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path + ": line 2, column"));
  }
}

TEST_F(BadModel, MissingFile) {
  EXPECT_THROW(ReadModelFile((dir_.path() / "absent.json").string()), InputError);
}

TEST_F(BadModel, UnknownSchema) {
  auto doc = Sample();
  doc["schema"] = "drillkit.scenario/1";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("schema: expected the schema \"drillkit.model/1\""));
}

TEST_F(BadModel, UnknownMajorVersion) {
  auto doc = Sample();
  doc["schema"] = "drillkit.model/2";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("schema: unsupported major version 2"));
}

TEST_F(BadModel, NewerMinorVersionIsRead) {
  auto doc = Sample();
  doc["schema"] = "drillkit.model/1.1";
  const std::string path = dir_.Write("minor.json", doc.dump());
  EXPECT_EQ(ReadModelFile(path).rocks.size(), 5u);
}

TEST_F(BadModel, MissingRequiredKey) {
  auto doc = Sample();
  doc["actuators"]["rotary"].erase("zeta");
  EXPECT_EQ(ErrorOf(doc), "actuators.rotary.zeta: required key is missing");
}

TEST_F(BadModel, WrongType) {
  auto doc = Sample();
  doc["rocks"]["sandy_shale"]["penetration_rate"]["x"] = "0.4889";
  EXPECT_EQ(ErrorOf(doc),
            "rocks.sandy_shale.penetration_rate.x: expected a finite number, got the string "
            "\"0.4889\"");
}

TEST_F(BadModel, NonFiniteNumber) {
  const std::string text =
      Sample().dump(2).replace(Sample().dump(2).find("\"b\": 0.664"), 10, "\"b\": 1e400");
  const std::string path = dir_.Write("inf.json", text);
  try {
    ReadModelFile(path);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path + ": line "));
    EXPECT_THAT(error.what(), HasSubstr("expected a finite number, got 1e400"));
  }
}

TEST_F(BadModel, NonPositiveK) {
  auto doc = Sample();
  doc["rocks"]["lawson_shale"]["penetration_rate"]["K"] = 0.0;
  EXPECT_EQ(
      ErrorOf(doc),
      "rocks.lawson_shale.penetration_rate.K: expected a number from 1e-12 to 1e+06, got 0.0");
}

TEST_F(BadModel, NonPositiveA) {
  auto doc = Sample();
  doc["rocks"]["brereton_limestone"]["disturbance_pressure"]["a"] = -6.098;
  EXPECT_EQ(
      ErrorOf(doc),
      "rocks.brereton_limestone.disturbance_pressure.a: expected a number from 1e-12 to 1e+06, "
      "got -6.098");
}

TEST_F(BadModel, NegativeDelay) {
  auto doc = Sample();
  doc["actuators"]["feed"]["delay_s"] = -0.2;
  EXPECT_EQ(ErrorOf(doc), "actuators.feed.delay_s: expected a number from 0 to 10, got -0.2");
}

// Every coefficient is bounded where it is read (docs/formats.md, "Model"): an exponent of
// 1e308 once overflowed the plant's depth to infinity and crashed the simulator.
TEST_F(BadModel, CoefficientsOutsideTheirRanges) {
  const std::pair<const char*, double> cases[] = {
      {"/rocks/sandy_shale/penetration_rate/x", 5.5},
      {"/rocks/sandy_shale/penetration_rate/y", -1.5},
      {"/rocks/sandy_shale/disturbance_pressure/b", 1e308},
      {"/rocks/sandy_shale/penetration_rate/K", 1e308},
      {"/rotary_droop/rpm_per_psi", 2.0},
      {"/actuators/rotary/wn_rad_per_s", 1e4},
      {"/actuators/rotary/gain", 100.0},
      {"/rig/max_feed_psi", 1e6},
      {"/rotation_friction/offset_psi", 1e5},
  };
  for (const auto& [pointer, value] : cases) {
    auto doc = Sample();
    doc[nlohmann::json::json_pointer(pointer)] = value;
    EXPECT_THAT(ErrorOf(doc), HasSubstr("expected a number")) << pointer;
  }
}

// A rock fitted from a log without a rotation load holds its penetration-rate law alone:
// marked rate_only, read back as it was written, refused by whatever needs P_dist.
TEST_F(BadModel, RateOnlyRockRoundTripsAndIsRefusedWhereP_distIsNeeded) {
  auto doc = Sample();
  doc["rocks"]["sandy_shale"].erase("disturbance_pressure");
  doc["rocks"]["sandy_shale"]["rate_only"] = true;
  const DrillModel model = ModelFromJson(doc, "rate-only.json");
  EXPECT_FALSE(model.rocks.at("sandy_shale").disturbance_pressure.has_value());
  EXPECT_EQ(ModelToJson(model)["rocks"]["sandy_shale"]["rate_only"], true);
  EXPECT_EQ(ModelToJson(ModelFromJson(ModelToJson(model), "again")), ModelToJson(model));
  try {
    model.DisturbanceLaw("sandy_shale");
    FAIL() << "expected the rock to be refused";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(),
                HasSubstr("rock \"sandy_shale\" holds its penetration-rate law alone"));
  }
  EXPECT_DOUBLE_EQ(model.DisturbanceLaw("lawson_shale").b,
                   model.rocks.at("lawson_shale").disturbance_pressure->b);

  doc["rocks"]["sandy_shale"].erase("rate_only");
  EXPECT_THAT(ErrorOf(doc),
              HasSubstr("rocks.sandy_shale: expected disturbance_pressure, or rate_only: true"));
  doc["rocks"]["sandy_shale"]["rate_only"] = true;
  doc["rocks"]["sandy_shale"]["disturbance_pressure"] = {{"a", 1.0}, {"b", 0.5}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("rate_only: expected no disturbance_pressure beside"));
}

TEST(RockIdFromName, AnyNameBecomesAValidId) {
  EXPECT_EQ(RockIdFromName("SWG/4"), "swg_4");
  EXPECT_EQ(RockIdFromName("Sandy Shale"), "sandy_shale");
  EXPECT_EQ(RockIdFromName("  Bankston Fork (LS-1)  "), "bankston_fork_ls_1");
  EXPECT_EQ(RockIdFromName("\"quoted\", with\nnewline"), "quoted_with_newline");
  EXPECT_EQ(RockIdFromName("***"), "rock");
  for (const char* name : {"SWG/4", "a", "___", "Ünïcode"})
    EXPECT_TRUE(IsRockId(RockIdFromName(name)));
}

TEST_F(BadModel, NonPositiveTimeConstant) {
  auto doc = Sample();
  doc["actuators"]["feed"]["tau_s"] = -0.3;
  EXPECT_EQ(ErrorOf(doc), "actuators.feed.tau_s: expected a number from 0.001 to 100, got -0.3");
}

TEST_F(BadModel, ZetaOutsideRange) {
  auto doc = Sample();
  doc["actuators"]["rotary"]["zeta"] = 0.0;
  EXPECT_EQ(ErrorOf(doc), "actuators.rotary.zeta: expected a number in (0, 5], got 0.0");
  doc["actuators"]["rotary"]["zeta"] = 5.5;
  EXPECT_EQ(ErrorOf(doc), "actuators.rotary.zeta: expected a number in (0, 5], got 5.5");
}

TEST_F(BadModel, MisspeltKey) {
  auto doc = Sample();
  doc["actuators"]["rotary"]["zeat"] = 0.65;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("actuators.rotary.zeat: unknown key"));
}

TEST_F(BadModel, BadRockId) {
  auto doc = Sample();
  doc["rocks"]["Sandy Shale"] = doc["rocks"]["sandy_shale"];
  EXPECT_THAT(ErrorOf(doc), HasSubstr("rocks.Sandy Shale: expected a rock id"));
}

TEST_F(BadModel, DiscardedFractionAboveOne) {
  auto doc = Sample();
  doc["rocks"]["sandy_shale"]["penetration_rate"]["discarded_fraction"] = 36.67;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("discarded_fraction: expected a fraction in [0, 1]"));
}

}  // namespace
}  // namespace drillkit::model

namespace drillkit::model {
namespace {

TEST_F(BadModel, UnknownWQuantity) {
  auto doc = Sample();
  doc["w_quantity"] = "bit_weight";
  EXPECT_THAT(
      ErrorOf(doc),
      HasSubstr("w_quantity: expected \"feed_pressure\" or \"weight_on_bit\", got \"bit_weight\""));
}

// A weight-on-bit model survives a write and a read; a feed-pressure model writes no key.
TEST(ModelFile, WQuantityRoundTrip) {
  DrillModel m = ReadModelFile(kSampleModel);
  EXPECT_EQ(m.w_quantity, WQuantity::kFeedPressure);
  EXPECT_FALSE(ModelToJson(m).contains("w_quantity"));
  m.w_quantity = WQuantity::kWeightOnBit;
  const testing::TempDir dir;
  const std::string path = (dir.path() / "wob.json").string();
  WriteModelFile(path, m);
  EXPECT_EQ(ReadModelFile(path).w_quantity, WQuantity::kWeightOnBit);
  try {
    InFeedPressure(ReadModelFile(path), path, "the simulator");
    ADD_FAILURE() << "a weight-on-bit model without hydraulics was run";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": rig.hydraulics: expected feed_area_in2 and "
                                           "torque_ft_lbf_per_psi for the simulator"));
  }
}

// The rig's hydraulics survive a write and a read, and a bad one is refused by its place.
TEST_F(BadModel, HydraulicsRoundTripAndBadValues) {
  DrillModel m = ReadModelFile(kSampleModel);
  EXPECT_FALSE(m.rig.hydraulics.has_value());
  EXPECT_FALSE(ModelToJson(m)["rig"].contains("hydraulics"));
  m.rig.hydraulics = Hydraulics{24.5, 3.25};
  const DrillModel back = ModelFromJson(ModelToJson(m), "m.json");
  ASSERT_TRUE(back.rig.hydraulics.has_value());
  EXPECT_EQ(back.rig.hydraulics->feed_area_in2, 24.5);
  EXPECT_EQ(back.rig.hydraulics->torque_ft_lbf_per_psi, 3.25);
  nlohmann::json doc = ModelToJson(m);
  doc["rig"]["hydraulics"]["feed_area_in2"] = 0.0;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("rig.hydraulics.feed_area_in2"));
  doc = ModelToJson(m);
  doc["rig"]["hydraulics"].erase("torque_ft_lbf_per_psi");
  EXPECT_THAT(ErrorOf(doc), HasSubstr("rig.hydraulics.torque_ft_lbf_per_psi"));
  doc = ModelToJson(m);
  doc["rig"]["hydraulics"]["cylinders"] = 2;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("rig.hydraulics.cylinders"));
}

// Eq 4.9 makes a weight-on-bit model a feed-pressure one exactly: with W_bit = beta W, every
// law of the converted model at W psi equals the weight-on-bit law at beta W klbf (closed
// form, to rounding), and the rest of the model is untouched.
TEST(ModelFile, WeightOnBitModelInFeedPressureIsExact) {
  DrillModel wob = ReadModelFile(kSampleModel);
  wob.w_quantity = WQuantity::kWeightOnBit;
  wob.rig.hydraulics = Hydraulics{30.0, 4.0};  // beta 0.03 klbf/psi
  const double beta = 0.03;
  const DrillModel psi = InFeedPressure(wob, "wob.json", "the simulator");
  EXPECT_EQ(psi.w_quantity, WQuantity::kFeedPressure);
  for (const auto& [id, rock] : wob.rocks) {
    SCOPED_TRACE(id);
    const Rock& converted = psi.rocks.at(id);
    for (const double feed_psi : {150.0, 800.0, 2600.0}) {
      const double w_klbf = beta * feed_psi;
      const double rate = rock.penetration_rate.RateFtPerHr(w_klbf, 90.0);
      EXPECT_NEAR(converted.penetration_rate.RateFtPerHr(feed_psi, 90.0), rate, 1e-12 * rate);
      const double dist = rock.disturbance_pressure->DistPsi(w_klbf);
      EXPECT_NEAR(converted.disturbance_pressure->DistPsi(feed_psi), dist, 1e-12 * dist);
      const double warren = rock.warren->DistPsi(w_klbf, 0.3);
      EXPECT_NEAR(converted.warren->DistPsi(feed_psi, 0.3), warren, 1e-12 * std::abs(warren));
    }
    EXPECT_EQ(converted.penetration_rate.x, rock.penetration_rate.x);
    EXPECT_EQ(converted.disturbance_pressure->b, rock.disturbance_pressure->b);
  }
  EXPECT_EQ(psi.rotation_friction.offset_psi, wob.rotation_friction.offset_psi);
  EXPECT_EQ(psi.rig.max_feed_psi, wob.rig.max_feed_psi);
  const DrillModel same = InFeedPressure(psi, "psi.json", "the simulator");
  EXPECT_EQ(same.rocks.at("sandy_shale").penetration_rate.K,
            psi.rocks.at("sandy_shale").penetration_rate.K);
}

}  // namespace
}  // namespace drillkit::model
