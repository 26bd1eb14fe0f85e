// Real third-party logs in ../shared/data/public read through the channel maps in
// tests/acquisition/maps/; expected values are the files' own first and last rows.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "acquisition/recording.h"
#include "acquisition/sources.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

std::string Shared(const std::string& relative) {
  return (std::filesystem::path(DRILLKIT_SHARED_DIR) / "data/public" / relative).string();
}
std::string Map(const std::string& name) {
  return testing::SourcePath("tests/acquisition/maps/" + name);
}

struct Table {
  std::vector<double> index;
  std::vector<std::vector<double>> channels;
  std::vector<OutputChannel> names;
  SourceInfo info;
};

Table ReadAll(const std::string& recording, const std::string& map_path) {
  RecordingReader reader(recording, ReadChannelMap(map_path), map_path);
  Table t;
  t.names = reader.channels();
  t.info = reader.info();
  t.channels.resize(t.names.size());
  Block block;
  while (reader.Next(block, 1000)) {
    t.index.insert(t.index.end(), block.index.begin(), block.index.end());
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      t.channels[c].insert(t.channels[c].end(), block.channels[c].begin(), block.channels[c].end());
    }
  }
  return t;
}

TEST(ThirdParty, VolveUsropDepthLog) {
  const Table t =
      ReadAll(Shared("volve-usrop/USROP_A1_F-7_depth.csv"), Map("equinor-depth-log.channels.json"));
  EXPECT_TRUE(t.info.depth_indexed);
  ASSERT_EQ(t.index.size(), 6389u);
  EXPECT_NEAR(t.index.front(), 301.231 / 0.3048, 1e-9);
  EXPECT_NEAR(t.index.back(), 633.536 / 0.3048, 1e-9);
  // Row 0: WOB 3.83413284261392 kkgf, torque 4.15999926651141 kN.m, ROP 64.5800017008 m/h,
  // 208 rpm.
  EXPECT_NEAR(t.channels[0].front(), 3.83413284261392 * 2.2046226218, 1e-9);
  EXPECT_NEAR(t.channels[1].front(), 4.15999926651141 * 737.5621493, 1e-6);
  EXPECT_NEAR(t.channels[2].front(), 64.5800017008 / 0.3048, 1e-6);
  EXPECT_DOUBLE_EQ(t.channels[3].front(), 208.0);
  EXPECT_DOUBLE_EQ(t.channels[3].back(), 143.0);
}

TEST(ThirdParty, RawVolveWithQuotedHeadersAndSparseCells) {
  const Table t = ReadAll(Shared("volve-usrop/raw_Volve_F-9_depth_85cols.csv"),
                          Map("witsml-raw-f9.channels.json"));
  EXPECT_EQ(t.info.column_names.size(), 86u);  // 87 columns less the depth index
  EXPECT_EQ(t.info.column_names[4], "Gas, C1 ppm");
  EXPECT_EQ(t.info.channels, 1);  // only the hookload is read; text columns are never parsed
  ASSERT_EQ(t.index.size(), 13830u);
  // Sparse: most rows have no hookload; they read as NaN, and the first row with one holds
  // a finite load.
  std::size_t finite = 0;
  for (const double v : t.channels[0]) finite += std::isfinite(v) ? 1 : 0;
  EXPECT_GT(finite, 100u);
  EXPECT_LT(finite, t.index.size());
}

TEST(ThirdParty, Cme550xGuhExport) {
  const Table t =
      ReadAll(Shared("diggs-geotech-mwd/BHID_B_8.guh"), Map("cme550x-guh.channels.json"));
  EXPECT_FALSE(t.info.depth_indexed);
  EXPECT_NEAR(t.info.sample_rate_hz, 1.0, 1e-12);
  EXPECT_EQ(t.info.column_units[0], "m");
  // 8581 rows at 1 s from 10:09:37 to 12:42:29 is 9172 s: rows are missing, and the
  // resampled grid spans the whole time with gaps.
  EXPECT_NEAR(t.index.back(), 9172.0 - 1.0, 1.0);
  // The last row: depth -14.63 m, pull-down 8 bar.
  const std::size_t depth = 0, pulldown = 3;
  EXPECT_NEAR(t.channels[depth].back(), 14.63 / 0.3048, 0.2 / 0.3048);
  EXPECT_NEAR(t.channels[pulldown].front(), 13.0 * 14.50377377, 1e-6);
}

TEST(ThirdParty, LimRotaryHoleWithUnitsRow) {
  const Table t = ReadAll(Shared("diggs-geotech-mwd/LIM_59650240611100849D_data_decoded.csv"),
                          Map("lim-rotary.channels.json"));
  ASSERT_EQ(t.index.size(), 54u);
  EXPECT_EQ(t.info.column_units[0], "s");
  EXPECT_DOUBLE_EQ(t.index[1], 0.04);
  EXPECT_DOUBLE_EQ(t.channels[0][1], 264.998);          // TP psi
  EXPECT_NEAR(t.channels[3][2], 2.20163 * 60.0, 1e-9);  // AS ft/min -> ft/hr
}

}  // namespace
}  // namespace drillkit::acquisition

namespace drillkit::acquisition {
namespace {

// Every frame of two sources equal, the first's `negate` columns negated (NaN equal to NaN).
void ExpectSameFrames(SampleSource& a, SampleSource& b, const std::vector<bool>& negate) {
  std::vector<double> va, ia, vb, ib;
  std::size_t frames = 0;
  const std::size_t width = negate.size();
  while (true) {
    const std::size_t na = a.Read(500, va, ia);
    const std::size_t nb = b.Read(500, vb, ib);
    ASSERT_EQ(na, nb);
    if (na == 0) break;
    ASSERT_EQ(ia, ib);
    for (std::size_t k = 0; k < va.size(); ++k) {
      const double x = negate[k % width] ? -va[k] : va[k];
      ASSERT_TRUE((std::isnan(x) && std::isnan(vb[k])) || x == vb[k])
          << "frame " << frames + k / width << ", column " << k % width << ": " << x << " vs "
          << vb[k];
    }
    frames += na;
  }
  EXPECT_GT(frames, 50u);
}

// SOURCE.md: orginal_3_11_B-2_diggs.xml is the DIGGS conversion of orginal_3_11_B-2.guh; the
// DIGGS depth is positive downward where the .guh writes it negative.
TEST(ThirdParty, DiggsXmlEqualsItsGuhExport) {
  const std::vector<std::string> names = {"Depth",         "RateOfPenetration",
                                          "RotationTool",  "PressurePulldown",
                                          "PressureFlush", "TorqueTach"};
  const auto diggs =
      OpenDiggs(Shared("diggs-geotech-mwd/orginal_3_11_B-2_diggs.xml"), names, std::nullopt);
  EXPECT_EQ(diggs->info().format, "DIGGS 2.6 XML, measurement while drilling, time-indexed");
  EXPECT_DOUBLE_EQ(diggs->info().sample_rate_hz, 1.0);
  EXPECT_EQ(diggs->info().column_units[1], "cm/min");
  const ChannelMap guh_map = ReadChannelMap(Map("cme550x-guh.channels.json"));
  const auto guh = OpenTextExport(Shared("diggs-geotech-mwd/orginal_3_11_B-2.guh"), guh_map.csv,
                                  std::nullopt, names);
  ExpectSameFrames(*diggs, *guh, {true, false, false, false, false, false});
}

// The LIM hole's DIGGS conversion against the CSV decoded from its netCDF (SOURCE.md names
// each column): the same times and values, column for column.
TEST(ThirdParty, DiggsXmlEqualsTheDecodedLimCsv) {
  const auto diggs =
      OpenDiggs(Shared("diggs-geotech-mwd/LIM_59650240611100849D_diggs.xml"),
                {"Measured Depth", "Rate of Penetration", "Hydraulic Crowd Pressure",
                 "Fluid Injection Pressure", "Hydraulic Torque Pressure", "Holdback Pressure",
                 "Shaft Rotational Speed", "Fluid Injection Volume Rate"},
                std::nullopt);
  CsvLayout layout;
  layout.units_row = true;
  layout.index_column = "time";
  const auto csv =
      OpenTextExport(Shared("diggs-geotech-mwd/LIM_59650240611100849D_data_decoded.csv"), layout,
                     std::nullopt, {"DEPTH", "AS", "TP", "IP", "TQ", "HP", "RSP", "IF"});
  ExpectSameFrames(*diggs, *csv, std::vector<bool>(8, false));
}

TEST(ThirdParty, DiggsErrorsNameThePlace) {
  const testing::TempDir dir;
  const auto error_of = [&](const std::string& text) {
    const std::string path = dir.Write("d.xml", text);
    try {
      OpenDiggs(path, {}, std::nullopt);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(
      error_of("<Diggs><unclosed></Diggs>"),
      ::testing::HasSubstr("d.xml: byte 19: expected an XML document: Start-end tags mismatch"));
  EXPECT_THAT(error_of("<description/>"),
              ::testing::HasSubstr("expected a DIGGS document (root element Diggs)"));
  const std::string head =
      "<Diggs xmlns=\"http://diggsml.org/schemas/2.6\"><MWDResult><timeDomain><TimeIntervalList "
      "unit=\"second\"><timeIntervalList>0 1 2</timeIntervalList></TimeIntervalList></timeDomain>"
      "<properties><Property><propertyName>ROP</propertyName><uom>m/h</uom><nullValue>9999"
      "</nullValue></Property></properties>";
  EXPECT_THAT(error_of(head + "<dataValues>1 2</dataValues></MWDResult></Diggs>"),
              ::testing::HasSubstr("dataValues: expected one tuple per time of the timeDomain "
                                   "(3), got 2"));
  EXPECT_THAT(
      error_of(head + "<dataValues>1 2,3 4</dataValues></MWDResult></Diggs>"),
      ::testing::HasSubstr("dataValues tuple 2: expected 1 values, one per Property, got 2"));
  EXPECT_THAT(
      [&] {
        OpenDiggs(Shared("diggs-geotech-mwd/orginal_3_11_B-2_diggs.xml"), {"Dept"}, std::nullopt);
      },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
          "<properties>: expected a property \"Dept\"; did you mean \"Depth\"")));
  // The null value reads as missing.
  const std::string path =
      dir.Write("ok.xml", head + "<dataValues>1 9999 3</dataValues></MWDResult></Diggs>");
  const auto source = OpenDiggs(path, {"ROP"}, std::nullopt, true);
  std::vector<double> values, index;
  ASSERT_EQ(source->Read(10, values, index), 3u);
  EXPECT_TRUE(std::isnan(values[1]));
  EXPECT_EQ(index, (std::vector<double>{0.0, 1.0, 2.0}));
}

}  // namespace
}  // namespace drillkit::acquisition
