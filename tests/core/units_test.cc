// SI outputs against the definitions of the units: 1 psi = 6.894757293168361 kPa (1 lbf over
// 1 in^2, 4.4482216152605 N / 6.4516e-4 m^2), 1 ft = 0.3048 m, 1 in = 25.4 mm, 1 klbf =
// 4.4482216152605 kN, 1 ft-lbf = 1.3558179483314004 N m.
#include "core/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

namespace drillkit {
namespace {

TEST(Units, ColumnsAreRenamedWithTheirFactors) {
  const auto si = [](const std::string& name) { return ColumnInSi(name); };
  EXPECT_EQ(si("feed_psi").name, "feed_kpa");
  EXPECT_DOUBLE_EQ(si("feed_psi").factor, 4.4482216152605 / 6.4516e-4 / 1000.0);
  EXPECT_EQ(si("depth_from_ft").name, "depth_from_m");
  EXPECT_DOUBLE_EQ(si("depth_from_ft").factor, 0.3048);
  EXPECT_EQ(si("rate_sd_ft_per_hr").name, "rate_sd_m_per_hr");
  EXPECT_DOUBLE_EQ(si("rate_sd_ft_per_hr").factor, 0.3048);
  EXPECT_EQ(si("rn_in_per_rev").name, "rn_mm_per_rev");
  EXPECT_DOUBLE_EQ(si("rn_in_per_rev").factor, 25.4);
  EXPECT_EQ(si("wob_klbf").name, "wob_kn");
  EXPECT_EQ(si("torque_ft_lbf").name, "torque_kn_m");
  EXPECT_DOUBLE_EQ(si("torque_ft_lbf").factor, 0.3048 * 4.4482216152605 / 1000.0);
  EXPECT_EQ(si("head_position_in").name, "head_position_mm");
  for (const std::string kept : {"rpm", "time_s", "rock", "vibration_axial_rms_g", "log"}) {
    EXPECT_EQ(si(kept).name, kept);
    EXPECT_EQ(si(kept).factor, 1.0);
  }
  // And back: every SI name returns to drillkit's, with the inverse factor.
  for (const std::string name : {"feed_psi", "depth_ft", "rate_ft_per_hr", "rn_sd_in_per_rev",
                                 "wob_sd_klbf", "dist_ft_lbf", "head_position_in", "rpm"}) {
    const ConvertedColumn there = ColumnInSi(name);
    const ConvertedColumn back = ColumnFromSi(there.name);
    EXPECT_EQ(back.name, name);
    EXPECT_NEAR(back.factor * there.factor, 1.0, 1e-15);
  }
}

TEST(Units, CsvIsConvertedCellByCell) {
  const auto csv = [](std::ostream& out) {
    out << "log,time_s,feed_psi,depth_ft,rn_in_per_rev\n"
        << "a.csv,1.5,1000,10,0.5\n"
        << "\"b, c.csv\",2.5,,-3.25,text\n";
  };
  std::ostringstream same;
  WriteCsvIn(UnitSystem::kDrillkit, same, csv);
  std::ostringstream expected;
  csv(expected);
  EXPECT_EQ(same.str(), expected.str());
  std::ostringstream si;
  WriteCsvIn(UnitSystem::kSi, si, csv);
  EXPECT_EQ(si.str(),
            "log,time_s,feed_kpa,depth_m,rn_mm_per_rev\n"
            "a.csv,1.5,6894.757293,3.048,12.7\n"
            "\"b, c.csv\",2.5,,-0.9906,text\n");
  EXPECT_EQ(UnitSystemFromName("si"), UnitSystem::kSi);
  EXPECT_EQ(UnitSystemFromName("drillkit"), UnitSystem::kDrillkit);
  EXPECT_FALSE(UnitSystemFromName("metric").has_value());
}

// A CSV far longer than the converter's 64 KiB buffer, its header with a quoted newline and
// its last record without one: every record converted as the short one is, none lost at a
// buffer's edge.
TEST(Units, LongCsvIsConvertedRecordByRecord) {
  const int records = 20000;
  const auto csv = [&](std::ostream& out) {
    out << "\"note\nfirst\",depth_ft\n";
    for (int k = 0; k < records; ++k) {
      out << "r" << k << ',' << k;
      if (k + 1 < records) out << '\n';
    }
  };
  std::ostringstream si;
  WriteCsvIn(UnitSystem::kSi, si, csv);
  std::ostringstream expected;
  expected << "\"note\nfirst\",depth_m\n";
  char number[32];
  for (int k = 0; k < records; ++k) {
    std::snprintf(number, sizeof number, "%.10g", k * 0.3048);
    expected << "r" << k << ',' << number << '\n';
  }
  ASSERT_GT(expected.str().size(), 4u * 65536u);
  EXPECT_EQ(si.str(), expected.str());
}

}  // namespace
}  // namespace drillkit
