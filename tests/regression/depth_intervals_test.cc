// Observations by depth interval against series and logs built with known values: every
// mean is a closed form of the generating rule.
#include "regression/depth_intervals.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::regression {
namespace {

using ::testing::HasSubstr;

model::Strata TwoRocks() {
  return model::Strata({{0.0, 10.0, "upper"}, {10.0, 40.0, "lower"}});
}

// 10 Hz rows drilling 0.01 ft per row from 5 ft (360 ft/hr), W = 1000 psi + 100 psi per ft
// of depth, N 60 rev/min; the bit lifted for rows 300-399 (depth held, off bottom).
AnalysisSeries Drilling() {
  AnalysisSeries series;
  double depth_ft = 5.0;
  for (int k = 0; k < 1000; ++k) {
    const bool on_bottom = k < 300 || k >= 400;
    if (on_bottom && k > 0) depth_ft += 0.01;
    SeriesRow row;
    row.time_s = 0.1 * k;
    row.depth_ft = depth_ft;
    row.hole_depth_ft = depth_ft;
    row.feed_psi = on_bottom ? 1000.0 + 100.0 * depth_ft : 0.0;
    row.rpm = 60.0;
    row.rot_psi = 2000.0;
    row.dist_psi = std::nan("");
    row.rate_ft_per_hr = on_bottom ? 360.0 : std::nan("");
    row.rn_in_per_rev = row.rate_ft_per_hr / 300.0;
    row.on_bottom = on_bottom;
    series.rows.push_back(row);
  }
  return series;
}

TEST(ObserveByDepth, OnBottomRowsAveragedPerInterval) {
  const AnalysisSeries series = Drilling();
  const std::vector<Observation> obs = ObserveByDepth(series, TwoRocks(), {1.0, 1});
  // 899 on-bottom steps of 0.01 ft from 5.00 ft: depth 5.00 to 13.99 ft, intervals 5 to 13.
  ASSERT_EQ(obs.size(), 9u);
  int samples = 0;
  for (const Observation& o : obs) {
    SCOPED_TRACE(o.depth_from_ft);
    samples += o.samples;
    EXPECT_EQ(o.state.stepped, "depth");
    EXPECT_GE(o.depth_ft, o.depth_from_ft);
    EXPECT_LT(o.depth_ft, o.depth_to_ft);
    EXPECT_DOUBLE_EQ(o.depth_to_ft - o.depth_from_ft, 1.0);
    // W is linear in depth, so its mean is W at the mean depth.
    EXPECT_NEAR(o.w, 1000.0 + 100.0 * o.depth_ft, 1e-9);
    EXPECT_DOUBLE_EQ(o.rate_ft_per_hr, 360.0);
    EXPECT_EQ(o.rock, o.depth_from_ft < 10.0 ? "upper" : "lower");
    EXPECT_DOUBLE_EQ(o.valid_fraction, 1.0);
  }
  EXPECT_EQ(samples, 900);  // the 100 rows off bottom left out
  // A whole interval holds 100 rows (1 ft at 0.01 ft a row); 8 ft (rows 300-399 lifted at
  // 7.99 ft) holds the rows either side of the lift.
  EXPECT_EQ(obs[1].samples, 100);
  EXPECT_EQ(obs[0].state.start_s, 0.0);
}

TEST(ObserveByDepth, IntervalMustBePositive) {
  EXPECT_THROW(ObserveByDepth(Drilling(), TwoRocks(), {0.0, 1}), Error);
  EXPECT_THROW(ObserveByDepth(Drilling(), TwoRocks(), {-1.0, 1}), Error);
}

// A depth-indexed export (m, as the Volve logs are) with weight on bit and torque: rows
// every 0.1 m, W and R constant per 10 m.
std::string DepthLog(const testing::TempDir& dir) {
  std::ostringstream csv;
  csv << "depth_m,wob_klbf,torque,rop,rpm\n";
  for (int k = 0; k < 600; ++k) {
    const double depth_m = 100.0 + 0.1 * k;
    const int block = k / 100;  // 10 m blocks
    csv << depth_m << ',' << 10.0 + block << ",5000," << 50.0 + 10.0 * block << ",120\n";
  }
  dir.Write("log.csv", csv.str());
  dir.Write("log.channels.json", R"({
    "schema": "drillkit.channels/1",
    "csv": {"index_column": "depth_m", "index": "depth", "index_unit": "m"},
    "channels": [
      {"column": "wob_klbf", "quantity": "weight_on_bit", "unit": "klbf"},
      {"column": "torque", "quantity": "torque", "unit": "ft_lbf"},
      {"column": "rop", "quantity": "penetration_rate", "unit": "ft/hr"},
      {"column": "rpm", "quantity": "rotary_speed", "unit": "rpm"}]})");
  return (dir.path() / "log.csv").string();
}

TEST(ObserveDepthIndexedLog, WeightOnBitAndTorquePerInterval) {
  const testing::TempDir dir;
  const std::string log = DepthLog(dir);
  const model::Strata strata({{0.0, 600.0, "rock"}});
  // 10 m = 32.8084 ft; intervals of 32.8084 ft from 328.084 ft (100 m) line up with the
  // blocks.
  const double interval_ft = 10.0 / 0.3048;
  const DepthLogObservations d = ObserveDepthIndexedLog(
      log, (dir.path() / "log.channels.json").string(), strata, {interval_ft, 1});
  EXPECT_EQ(d.quantities.w, acquisition::Quantity::kWeightOnBit);
  EXPECT_EQ(d.quantities.rotation, acquisition::Quantity::kTorque);
  EXPECT_EQ(ColumnsFor(d.quantities).w, "wob_klbf");
  EXPECT_EQ(ColumnsFor(d.quantities).dist_sd, "dist_sd_ft_lbf");
  int samples = 0;
  for (const Observation& o : d.observations) samples += o.samples;
  EXPECT_EQ(samples, 600);
  // The interval holding a whole block has W 10 + block klbf and R 50 + 10 block ft/hr.
  for (const Observation& o : d.observations) {
    if (o.samples < 90) continue;  // an edge interval split by rounding at a block's end
    const double block = std::round(o.w - 10.0);
    EXPECT_NEAR(o.w, 10.0 + block, 0.12) << o.depth_from_ft;
    EXPECT_NEAR(o.rotation, 5000.0, 1e-9);
    EXPECT_NEAR(o.rpm, 120.0, 1e-12);
    EXPECT_TRUE(std::isnan(o.dist));  // no friction line for a torque log
    EXPECT_TRUE(std::isnan(o.state.start_s));
    EXPECT_EQ(o.rock, "rock");
  }
}

// Below the strata file's column an observation has no rock, rather than the bottom layer's.
TEST(ObserveDepthIndexedLog, NoRockOutsideTheStrata) {
  const testing::TempDir dir;
  const std::string log = DepthLog(dir);
  const model::Strata strata({{0.0, 400.0, "rock"}});
  const DepthLogObservations d =
      ObserveDepthIndexedLog(log, (dir.path() / "log.channels.json").string(), strata, {10.0, 1});
  for (const Observation& o : d.observations)
    EXPECT_EQ(o.rock, o.depth_ft <= 400.0 ? "rock" : "") << o.depth_ft;
}

TEST(ObserveDepthIndexedLog, TimeIndexedLogOrMissingWIsRefused) {
  const testing::TempDir dir;
  const std::string log = DepthLog(dir);
  dir.Write("no_w.json", R"({
    "schema": "drillkit.channels/1",
    "csv": {"index_column": "depth_m", "index": "depth", "index_unit": "m"},
    "channels": [
      {"column": "rop", "quantity": "penetration_rate", "unit": "ft/hr"},
      {"column": "rpm", "quantity": "rotary_speed", "unit": "rpm"}]})");
  const model::Strata strata({{0.0, 600.0, "rock"}});
  try {
    ObserveDepthIndexedLog(log, (dir.path() / "no_w.json").string(), strata);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_w.json: channels: expected a feed_pressure or "
                                    "weight_on_bit channel"));
  }
  const std::string flac = testing::SourcePath("samples/logs/actuator-steps.flac");
  EXPECT_THROW(ObserveDepthIndexedLog(flac, acquisition::SidecarMapPath(flac), strata), InputError);
}

}  // namespace
}  // namespace drillkit::regression
