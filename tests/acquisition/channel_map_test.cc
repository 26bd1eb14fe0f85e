#include "acquisition/channel_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "acquisition/field_layout.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

using ::testing::HasSubstr;

// Section 4.2's conversions, each from its closed form.
TEST(Calibration, LinearTableAndPulse) {
  Calibration linear;
  linear.gain = 500.0;
  linear.offset = -20.0;
  EXPECT_DOUBLE_EQ(linear.Apply(2.0), 980.0);
  EXPECT_DOUBLE_EQ(linear.Invert(980.0), 2.0);

  Calibration table;
  table.kind = Calibration::Kind::kTable;
  table.table_volts = {0.0, 1.0, 3.0};
  table.table_values = {0.0, 100.0, 500.0};
  EXPECT_DOUBLE_EQ(table.Apply(2.0), 300.0);
  EXPECT_DOUBLE_EQ(table.Apply(-1.0), 0.0);  // held at the ends
  EXPECT_DOUBLE_EQ(table.Apply(9.0), 500.0);
  EXPECT_DOUBLE_EQ(table.Invert(300.0), 2.0);

  // 78 teeth per revolution through 100 Hz/V: 1 V is 100 pulses/s = 100/78 rev/s.
  Calibration pulse;
  pulse.kind = Calibration::Kind::kPulse;
  pulse.hz_per_volt = 100.0;
  pulse.pulses_per_rev = 78.0;
  EXPECT_DOUBLE_EQ(pulse.Apply(1.0), 6000.0 / 78.0);
  EXPECT_NEAR(pulse.Invert(pulse.Apply(0.37)), 0.37, 1e-15);
}

TEST(Quantity, UnitConversions) {
  EXPECT_NEAR(ConversionToInternal(Quantity::kFeedPressure, "bar")->factor, 14.50377, 1e-5);
  EXPECT_NEAR(ConversionToInternal(Quantity::kHeadPosition, "in")->factor, 1.0 / 12.0, 1e-15);
  EXPECT_NEAR(ConversionToInternal(Quantity::kWeightOnBit, "kkgf")->factor, 2.20462, 1e-5);
  EXPECT_NEAR(ConversionToInternal(Quantity::kPenetrationRate, "m/h")->factor, 3.28084, 1e-5);
  EXPECT_NEAR(ConversionToInternal(Quantity::kRotarySpeed, "Hz")->factor, 60.0, 0.0);
  EXPECT_FALSE(ConversionToInternal(Quantity::kFeedPressure, "ft").has_value());
}

TEST(ChannelMap, FieldLayoutRoundTrip) {
  RigFacts rig;
  rig.deck_height_ft = 2.5;
  const ChannelMap map = FieldTestChannelMap(FieldLayout::kFull, 1000.0, rig);
  const ChannelMap copy = ChannelMapFromJson(ChannelMapToJson(map), "mem");
  EXPECT_EQ(ChannelMapToJson(copy), ChannelMapToJson(map));
  ASSERT_EQ(copy.channels.size(), 16u);
  EXPECT_EQ(*copy.channel_count, 16);
  EXPECT_TRUE(copy.channels[0].minus_retention);
  EXPECT_EQ(copy.channels[2].calibration.kind, Calibration::Kind::kPulse);
  EXPECT_DOUBLE_EQ(copy.rig.deck_height_ft, 2.5);
  EXPECT_EQ(SidecarMapPath("/a/b/hole7.flac"), "/a/b/hole7.channels.json");
}

class BadChannelMap : public ::testing::Test {
 protected:
  static nlohmann::json Base() {
    return ChannelMapToJson(FieldTestChannelMap(FieldLayout::kField, 100.0, RigFacts{}));
  }
  static std::string ErrorOf(const nlohmann::json& doc) {
    try {
      ChannelMapFromJson(doc, "m.json");
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }
};

TEST_F(BadChannelMap, UnknownQuantity) {
  auto doc = Base();
  doc["channels"][1]["quantity"] = "torque_pressure";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("m.json: channels[1].quantity: unknown quantity "
                                      "\"torque_pressure\" (expected one of: feed_pressure"));
}

TEST_F(BadChannelMap, IndexAndColumnBothOrNeither) {
  auto doc = Base();
  doc["channels"][0]["column"] = "W";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channels[0]: expected exactly one of index"));
  doc = Base();
  doc["channels"][0].erase("index");
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channels[0]: expected exactly one of index"));
}

TEST_F(BadChannelMap, DuplicateIndexOrQuantity) {
  auto doc = Base();
  doc["channels"][1]["index"] = 0;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channels[1].index: channel index used twice"));
  doc = Base();
  doc["channels"][1]["quantity"] = "feed_pressure";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channels[1].quantity: quantity mapped twice"));
}

TEST_F(BadChannelMap, TableNotIncreasing) {
  auto doc = Base();
  doc["channels"][3]["calibration"] = {{"table", {{"volts", {0, 2, 1}}, {"values", {0, 1, 2}}}}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channels[3].calibration.table.volts[2]: expected strictly "
                                      "increasing volts"));
}

TEST_F(BadChannelMap, UnitThatDoesNotFit) {
  auto doc = Base();
  doc["channels"][0]["unit"] = "rpm";
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channels[0].unit: expected a unit of feed_pressure (psi, "
                                      "kPa, MPa, bar, Pa), got \"rpm\""));
  // A near miss is named with the accepted spelling.
  doc = Base();
  doc["channels"][0]["quantity"] = "torque";
  doc["channels"][0].erase("minus_retention");
  doc["channels"][0]["unit"] = "kNm";
  EXPECT_EQ(ErrorOf(doc),
            "m.json: channels[0].unit: expected a unit of torque (ft_lbf, kN.m, N.m), got \"kNm\"; "
            "did you mean \"kN.m\"?");
}

TEST_F(BadChannelMap, HalfARotationPair) {
  auto doc = Base();
  doc["channels"][1]["quantity"] = "rotation_pressure_inlet";
  EXPECT_THAT(ErrorOf(doc),
              HasSubstr("expected both rotation_pressure_inlet and rotation_pressure_outlet"));
}

TEST_F(BadChannelMap, ChannelCountOutOfRange) {
  auto doc = Base();
  doc["channel_count"] = 65;
  EXPECT_THAT(ErrorOf(doc), HasSubstr("channel_count: expected 1 to 64 channels"));
}

// The rig's hydraulics (eqs 4.9, 4.12) survive a write and a read; a bad one is refused by
// its place in the map.
TEST_F(BadChannelMap, RigHydraulics) {
  RigFacts rig;
  rig.hydraulics = model::Hydraulics{22.0, 3.5};
  const ChannelMap copy = ChannelMapFromJson(
      ChannelMapToJson(FieldTestChannelMap(FieldLayout::kField, 100.0, rig)), "mem");
  ASSERT_TRUE(copy.rig.hydraulics.has_value());
  EXPECT_EQ(copy.rig.hydraulics->feed_area_in2, 22.0);
  EXPECT_EQ(copy.rig.hydraulics->torque_ft_lbf_per_psi, 3.5);
  EXPECT_FALSE(
      ChannelMapToJson(FieldTestChannelMap(FieldLayout::kField, 100.0, RigFacts{}))["rig"].contains(
          "hydraulics"));
  auto doc = Base();
  doc["rig"]["hydraulics"] = {{"feed_area_in2", -22.0}, {"torque_ft_lbf_per_psi", 3.5}};
  EXPECT_THAT(ErrorOf(doc), HasSubstr("m.json: rig.hydraulics.feed_area_in2: expected a number"));
  doc["rig"]["hydraulics"] = {{"feed_area_in2", 22.0}};
  EXPECT_THAT(ErrorOf(doc),
              HasSubstr("m.json: rig.hydraulics.torque_ft_lbf_per_psi: required key is missing"));
}

TEST(ChannelMap, RequireNamesTheTask) {
  ChannelMap map = FieldTestChannelMap(FieldLayout::kField, 100.0, RigFacts{});
  EXPECT_NO_THROW(map.Require(Quantity::kHeadPosition, "hole depth", "m.json"));
  try {
    map.Require(Quantity::kFeedSetpoint, "feed step identification", "m.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "m.json: channels: expected a feed_setpoint channel, which feed step "
                 "identification needs");
  }
}

}  // namespace
}  // namespace drillkit::acquisition
