// Observation tables: drillkit's own CSV round trip, users' tables through a column map,
// and every bad input named by file, line and column.
#include "regression/observation_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "model/drill_model.h"
#include "model/strata.h"
#include "tests/test_support.h"

namespace drillkit::regression {
namespace {

using ::testing::HasSubstr;

ObservationTable TwoRows(acquisition::Quantity w) {
  ObservationTable t;
  t.quantities.w = w;
  for (int k = 0; k < 2; ++k) {
    Observation o;
    o.state = {1, "feed", 10.0 * k, 10.0 * k + 30, 10.0 * k + 5, 10.0 * k + 28};
    o.depth_ft = 5.0 + k, o.depth_from_ft = 4.9 + k, o.depth_to_ft = 5.1 + k;
    o.rock = "sandy_shale";
    o.w = 1000.0 + 250 * k, o.w_sd = 1.5, o.rpm = 60.0, o.rpm_sd = 0.1, o.rpm_setpoint = 65.0;
    o.rotation = 1500.0, o.rotation_sd = 2.0, o.dist = std::nan(""), o.dist_sd = std::nan("");
    o.rate_ft_per_hr = 100.0 + k, o.rate_sd_ft_per_hr = 3.0, o.rn_in_per_rev = 0.33;
    o.rn_sd_in_per_rev = 0.01, o.vibration_axial_rms_g = 0.2, o.vibration_transverse_rms_g = 0.3;
    o.vibration_longitudinal_rms_g = std::nan(""), o.bailing_air_psi = 45.0;
    o.samples = 230, o.valid_fraction = 1.0;
    t.logs.push_back("a.flac");
    t.rows.push_back(o);
  }
  return t;
}

TEST(ObservationTable, RoundTripBothKindsOfW) {
  for (const auto w : {acquisition::Quantity::kFeedPressure, acquisition::Quantity::kWeightOnBit}) {
    const testing::TempDir dir;
    std::ostringstream text;
    WriteObservationsCsv(TwoRows(w), text);
    const ObservationTable back = ReadObservationsCsv(dir.Write("obs.csv", text.str()));
    EXPECT_EQ(back.quantities.w, w);
    ASSERT_EQ(back.rows.size(), 2u);
    const Observation& o = back.rows[1];
    EXPECT_EQ(back.logs[1], "a.flac");
    EXPECT_EQ(o.rock, "sandy_shale");
    EXPECT_EQ(o.state.test, 1);
    EXPECT_EQ(o.state.stepped, "feed");
    EXPECT_DOUBLE_EQ(o.w, 1250.0);
    EXPECT_DOUBLE_EQ(o.rpm_setpoint, 65.0);
    EXPECT_DOUBLE_EQ(o.rate_ft_per_hr, 101.0);
    EXPECT_TRUE(std::isnan(o.dist));
    EXPECT_EQ(o.samples, 230);
  }
}

TEST(ObservationTable, BadCellsAreNamedByLineAndColumn) {
  const testing::TempDir dir;
  std::ostringstream text;
  WriteObservationsCsv(TwoRows(acquisition::Quantity::kFeedPressure), text);
  std::string csv = text.str();
  const std::string good = csv;
  csv.replace(csv.find("1250"), 4, "12x0");
  try {
    ReadObservationsCsv(dir.Write("bad.csv", csv));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("bad.csv: line 3, column feed_psi: expected a number, got \"12x0\""));
  }
  csv = good;
  csv.replace(csv.find(",rpm,"), 5, ",speed,");
  try {
    ReadObservationsCsv(dir.Write("missing.csv", csv));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.csv: header: expected a column named \"rpm\""));
  }
  csv = good + "a.flac,3\n";
  try {
    ReadObservationsCsv(dir.Write("short.csv", csv));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("short.csv: line 4: expected 29 cells as in the header, got 2"));
  }
  EXPECT_THROW(ReadObservationsCsv((dir.path() / "none.csv").string()), InputError);
}

TEST(ObservationColumnMap, UnitsAndSeriesColumns) {
  const testing::TempDir dir;
  const std::string csv = dir.Write("t.csv",
                                    "\xEF\xBB\xBFname ,blades,WOB,RPM,ROP\n"
                                    "A,4,2000,100,10\nA,5,3000,100,20\n");
  const std::string map = dir.Write("m.json", R"({"schema": "drillkit.observation-columns/1",
      "w": {"column": "WOB", "quantity": "weight_on_bit", "unit": "lbf"},
      "rpm": {"column": "RPM"}, "rate": {"column": "ROP", "unit": "m/h"},
      "rock": ["name", "blades"]})");
  const ObservationTable t = ReadObservationsCsv(csv, ReadObservationColumnMap(map));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.quantities.w, acquisition::Quantity::kWeightOnBit);
  EXPECT_EQ(t.rows[0].rock, "A/4");
  EXPECT_DOUBLE_EQ(t.rows[1].w, 3.0);                          // klbf
  EXPECT_NEAR(t.rows[0].rate_ft_per_hr, 10.0 / 0.3048, 1e-9);  // ft/hr
  EXPECT_NEAR(t.rows[0].rn_in_per_rev, t.rows[0].rate_ft_per_hr / 500.0, 1e-12);

  const std::string bad_unit = dir.Write("u.json", R"({"schema": "drillkit.observation-columns/1",
      "w": {"column": "WOB", "unit": "furlong"}, "rpm": {"column": "RPM"},
      "rate": {"column": "ROP"}, "rock": "name"})");
  try {
    ReadObservationColumnMap(bad_unit);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("u.json: w.unit: expected a unit of feed_pressure"));
  }
  const std::string bad_quantity =
      dir.Write("q.json", R"({"schema": "drillkit.observation-columns/1",
      "w": {"column": "WOB", "quantity": "torque"}, "rpm": {"column": "RPM"},
      "rate": {"column": "ROP"}, "rock": "name"})");
  EXPECT_THROW(ReadObservationColumnMap(bad_quantity), InputError);
  const std::string no_column = dir.Write("c.json", R"({"schema": "drillkit.observation-columns/1",
      "w": {"column": "Weight"}, "rpm": {"column": "RPM"}, "rate": {"column": "ROP"},
      "rock": "name"})");
  EXPECT_THROW(ReadObservationsCsv(csv, ReadObservationColumnMap(no_column)), InputError);
}

// dist = rotation - (offset + per_rpm N) (eq 5.9), its mean and sample standard deviation
// from the accumulator's sums of load and speed once the line is given, against the two-pass
// definitions over the samples themselves: a 2000 psi load with a 3 psi spread, where naive
// sums of squares would lose six digits (1e-10 of the spread left; the sums of deviations
// from the first sample keep it to 1e-12, the rotation load's own spread too). Samples
// missing either value carry no dist.
TEST(ObservationAccumulator, DistIsTheLoadLessTheFrictionLineAtEachSample) {
  const model::RotationFriction friction{300.0, 2.0, {}};
  ObservationAccumulator accumulator;
  std::vector<double> dist, rotation;
  for (int i = 0; i < 400; ++i) {
    const double rot = 2000.0 + 3.0 * std::sin(0.7 * i);
    const double rpm = 60.0 + 0.5 * std::cos(1.3 * i);
    const bool missing = i % 50 == 7;
    accumulator.Add({10.0,
                     500.0,
                     missing ? std::nan("") : rpm,
                     std::nan(""),
                     rot,
                     50.0,
                     0.1,
                     {std::nan(""), std::nan(""), std::nan("")},
                     std::nan("")});
    rotation.push_back(rot);
    if (!missing) dist.push_back(rot - (300.0 + 2.0 * rpm));
  }
  const auto two_pass = [](const std::vector<double>& v, double& mean, double& sd) {
    mean = 0.0;
    for (const double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double spread = 0.0;
    for (const double x : v) spread += (x - mean) * (x - mean);
    sd = std::sqrt(spread / static_cast<double>(v.size() - 1));
  };
  double mean = 0.0, sd = 0.0, rotation_mean = 0.0, rotation_sd = 0.0;
  two_pass(dist, mean, sd);
  two_pass(rotation, rotation_mean, rotation_sd);
  const model::Strata strata({{0.0, 100.0, "x"}});
  const Observation o = accumulator.Finish(State{}, strata, friction);
  EXPECT_NEAR(o.dist, mean, 1e-12 * std::abs(mean));
  EXPECT_NEAR(o.dist_sd, sd, 1e-12 * sd);
  EXPECT_NEAR(o.rotation, rotation_mean, 1e-12 * rotation_mean);
  EXPECT_NEAR(o.rotation_sd, rotation_sd, 1e-12 * rotation_sd);
  const Observation without = accumulator.Finish(State{}, strata, std::nullopt);
  EXPECT_TRUE(std::isnan(without.dist));
  EXPECT_TRUE(std::isnan(without.dist_sd));
}

}  // namespace
}  // namespace drillkit::regression
