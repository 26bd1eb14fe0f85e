// The survey of a log without a map and the map drafted from it, held to the real third-party
// logs of ../shared/data/public and to the channel maps in tests/acquisition/maps/, which were
// written by hand from each source's documentation (SOURCE.md), not from the survey.
#include "acquisition/survey.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "acquisition/number_text.h"
#include "acquisition/recording.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

using ::testing::HasSubstr;

std::string Shared(const std::string& relative) {
  return (std::filesystem::path(DRILLKIT_SHARED_DIR) / "data/public" / relative).string();
}
std::string HandMap(const std::string& name) {
  return testing::SourcePath("tests/acquisition/maps/" + name);
}

const ColumnSurvey& Column(const FileSurvey& survey, const std::string& name) {
  for (const ColumnSurvey& column : survey.columns) {
    if (column.name == name) return column;
  }
  throw std::runtime_error("no column " + name);
}

// Quantity -> (column, unit, gain) of every mapped channel.
std::map<Quantity, std::tuple<std::string, std::string, double>> Mapped(const ChannelMap& map) {
  std::map<Quantity, std::tuple<std::string, std::string, double>> mapped;
  for (const ChannelSpec& c : map.channels) {
    if (c.quantity == Quantity::kUnused) continue;
    mapped[c.quantity] = {*c.column, c.unit, c.calibration.gain};
  }
  return mapped;
}

// Every channel both maps read, sample for sample.
void ExpectSameValues(const std::string& log, const ChannelMap& drafted, const std::string& hand) {
  RecordingReader a(log, drafted, "drafted");
  RecordingReader b(log, ReadChannelMap(hand), hand);
  std::map<Quantity, std::size_t> in_a;
  for (std::size_t c = 0; c < a.channels().size(); ++c) in_a[a.channels()[c].quantity] = c;
  Block block_a, block_b;
  std::size_t compared = 0;
  while (b.Next(block_b, 1000)) {
    ASSERT_TRUE(a.Next(block_a, 1000));
    ASSERT_EQ(block_a.index, block_b.index);
    for (std::size_t c = 0; c < b.channels().size(); ++c) {
      const auto it = in_a.find(b.channels()[c].quantity);
      if (it == in_a.end()) continue;
      for (std::size_t k = 0; k < block_b.channels[c].size(); ++k) {
        const double x = block_a.channels[it->second][k], y = block_b.channels[c][k];
        ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y)
            << b.channels()[c].name << " at " << block_b.index[k];
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000u);
}

TEST(Survey, VolveDepthLogColumnsUnitsAndRange) {
  const FileSurvey s = SurveyRecording(Shared("volve-usrop/USROP_A1_F-7_depth.csv"));
  EXPECT_EQ(s.format, "delimited text, ',' separated");
  ASSERT_TRUE(s.has_index);
  EXPECT_TRUE(s.depth_indexed);
  EXPECT_EQ(s.index_name, "Measured Depth m");
  EXPECT_EQ(s.index_unit, "m");
  // The file's own first and last rows.
  EXPECT_EQ(s.rows, 6389);
  EXPECT_DOUBLE_EQ(s.first_index, 301.231);
  EXPECT_DOUBLE_EQ(s.last_index, 633.536);
  ASSERT_EQ(s.columns.size(), 12u);  // 13 header cells less the index
  EXPECT_EQ(Column(s, "Weight on Bit kkgf").unit, "kkgf");
  EXPECT_EQ(Column(s, "Weight on Bit kkgf").unit_from, "header");
  EXPECT_EQ(Column(s, "Hole Depth (TVD) m").unit, "m");
  EXPECT_EQ(Column(s, "Mud Density In g/cm3").unit, "g/cm3");
  EXPECT_EQ(Column(s, "USROP Gamma gAPI").unit, "gAPI");
  EXPECT_DOUBLE_EQ(Column(s, "Diameter mm").low, 444.5);
  EXPECT_DOUBLE_EQ(Column(s, "Diameter mm").high, 444.5);
  EXPECT_EQ(Column(s, "Average Rotary Speed rpm").numbers, 6389);
  EXPECT_EQ(Column(s, "Average Rotary Speed rpm").missing, 0);
  // The constant bit size, 444.5 mm, is the 17.5 in section.
  ASSERT_TRUE(s.bit_diameter_in.has_value());
  EXPECT_NEAR(*s.bit_diameter_in, 17.5, 1e-12);
}

TEST(Survey, VolveDraftMapsWobTorqueRateAndSpeedAsTheHandMap) {
  const std::string log = Shared("volve-usrop/USROP_A1_F-7_depth.csv");
  const ChannelMap drafted = DraftChannelMap(SurveyRecording(log));
  const ChannelMap hand = ReadChannelMap(HandMap("equinor-depth-log.channels.json"));
  EXPECT_EQ(drafted.csv.index_column, hand.csv.index_column);
  EXPECT_EQ(drafted.csv.index, CsvLayout::Index::kDepth);
  EXPECT_EQ(drafted.csv.index_unit, "m");
  const auto d = Mapped(drafted);
  for (const auto& [quantity, entry] : Mapped(hand)) {
    ASSERT_TRUE(d.count(quantity)) << QuantityName(quantity);
    EXPECT_EQ(d.at(quantity), entry) << QuantityName(quantity);
  }
  EXPECT_DOUBLE_EQ(drafted.rig.bit_diameter_in, hand.rig.bit_diameter_in);
  ExpectSameValues(log, drafted, HandMap("equinor-depth-log.channels.json"));
}

TEST(Survey, GuhDraftFindsSectionsUnitsRowAndTheDepthSign) {
  const std::string log = Shared("diggs-geotech-mwd/BHID_B_8.guh");
  const FileSurvey s = SurveyRecording(log);
  EXPECT_EQ(s.layout.header_after, "[PARAMETER]");
  EXPECT_EQ(s.layout.data_after, "[DATA]");
  EXPECT_EQ(s.layout.data_until, "[FOOTER]");
  EXPECT_TRUE(s.layout.units_row);
  EXPECT_EQ(s.layout.delimiter, ';');
  EXPECT_EQ(s.layout.index, CsvLayout::Index::kTimestamp);
  EXPECT_EQ(s.index_name, "Datum");
  EXPECT_DOUBLE_EQ(s.sample_rate_hz, 1.0);
  EXPECT_EQ(Column(s, "RateOfPenetration").unit, "cm/min");
  EXPECT_EQ(Column(s, "RateOfPenetration").unit_from, "units row");
  // SOURCE.md: the hole reaches 14.6 m, written negative downward.
  EXPECT_DOUBLE_EQ(Column(s, "Depth").low, -14.63);
  const ChannelMap drafted = DraftChannelMap(s);
  const ChannelMap hand = ReadChannelMap(HandMap("cme550x-guh.channels.json"));
  const auto d = Mapped(drafted);
  for (const auto& [quantity, entry] : Mapped(hand)) {
    ASSERT_TRUE(d.count(quantity)) << QuantityName(quantity);
    EXPECT_EQ(d.at(quantity), entry) << QuantityName(quantity);
  }
  // The torque column, in % of the rig's maximum, is the rotation-pressure proxy of SOURCE.md:
  // drafted with a placeholder gain that its comment says to set.
  ASSERT_TRUE(d.count(Quantity::kRotationPressure));
  EXPECT_EQ(std::get<0>(d.at(Quantity::kRotationPressure)), "TorqueTach");
  for (const ChannelSpec& c : drafted.channels) {
    if (c.column == "TorqueTach") {
      EXPECT_THAT(c.comment, HasSubstr("placeholder"));
    }
    if (c.column == "RotationShaft") {
      EXPECT_EQ(c.quantity, Quantity::kUnused);
    }
  }
  ExpectSameValues(log, drafted, HandMap("cme550x-guh.channels.json"));
}

TEST(Survey, LimRecordsTorqueInPsiAsTheRotationPressure) {
  const FileSurvey s =
      SurveyRecording(Shared("diggs-geotech-mwd/LIM_59650240611100849D_data_decoded.csv"));
  const auto d = Mapped(DraftChannelMap(s));
  // SOURCE.md: TP thrust (feed) pressure, TQ torque as a pressure, RSP rpm, AS advance speed.
  EXPECT_EQ(std::get<0>(d.at(Quantity::kFeedPressure)), "TP");
  EXPECT_EQ(std::get<0>(d.at(Quantity::kRotationPressure)), "TQ");
  EXPECT_EQ(std::get<0>(d.at(Quantity::kRotarySpeed)), "RSP");
  EXPECT_EQ(std::get<0>(d.at(Quantity::kPenetrationRate)), "AS");
  EXPECT_EQ(std::get<1>(d.at(Quantity::kPenetrationRate)), "ft/min");
  EXPECT_EQ(d.count(Quantity::kTorque), 0u);
}

TEST(Survey, SoundFileChannelsAreListedAndLeftForTheUser) {
  const FileSurvey s =
      SurveyRecording(testing::SourcePath("samples/logs/feed-steps-five-rocks.flac"));
  EXPECT_EQ(s.kind, FileSurvey::Kind::kSound);
  EXPECT_DOUBLE_EQ(s.sample_rate_hz, 100.0);
  ASSERT_EQ(s.columns.size(), 8u);
  for (const ColumnSurvey& c : s.columns) {
    EXPECT_EQ(c.guess, Quantity::kUnused);
    EXPECT_LE(c.high, 1.0);  // normalised samples
    EXPECT_GE(c.low, -1.0);
  }
  const ChannelMap drafted = DraftChannelMap(s);
  EXPECT_EQ(*drafted.channel_count, 8);
  EXPECT_DOUBLE_EQ(*drafted.sample_rate_hz, 100.0);
}

TEST(Survey, HeaderUnitsInEveryUsualSpelling) {
  const testing::TempDir dir;
  const std::string log = dir.Write("log.csv",
                                    "Time (s);WOB [klb];Torque kNm;feed_psi;RPM;ROP (ft/h)\n"
                                    "0;1;2;3;4;5\n"
                                    "0,1;1;2;3;4;5\n"
                                    "0,2;1;2;3;4;5\n");
  const FileSurvey s = SurveyRecording(log);
  EXPECT_EQ(s.layout.delimiter, ';');
  EXPECT_EQ(s.index_name, "Time (s)");
  // Decimal commas under a ';' delimiter: 10 Hz.
  EXPECT_NEAR(s.sample_rate_hz, 10.0, 1e-9);
  const auto d = Mapped(DraftChannelMap(s));
  EXPECT_EQ(d.at(Quantity::kWeightOnBit), std::make_tuple("WOB [klb]", "klbf", 1.0));
  EXPECT_EQ(d.at(Quantity::kTorque), std::make_tuple("Torque kNm", "kN.m", 1.0));
  EXPECT_EQ(d.at(Quantity::kFeedPressure), std::make_tuple("feed_psi", "psi", 1.0));
  EXPECT_EQ(d.at(Quantity::kRotarySpeed), std::make_tuple("RPM", "rpm", 1.0));
  EXPECT_EQ(d.at(Quantity::kPenetrationRate), std::make_tuple("ROP (ft/h)", "ft/h", 1.0));
}

TEST(Survey, Latin1HeaderSurvivesIntoTheMapAndIsReadBack) {
  const testing::TempDir dir;
  const std::string log = dir.Write("latin1.csv",
                                    "time_s,Temp \xB0"
                                    "C,WOB klbf\n0,1,2\n1,1,2\n2,1,2\n");
  const ChannelMap drafted = DraftChannelMap(SurveyRecording(log));
  const std::string text = ChannelMapText(drafted);  // would throw on invalid UTF-8
  EXPECT_THAT(text, HasSubstr("Temp \u00B0C"));
  const std::string map_path = dir.Write("latin1.channels.json", text);
  RecordingReader reader(log, ReadChannelMap(map_path), map_path);
  EXPECT_EQ(reader.info().column_names[0], "Temp \u00B0C");
}

// Text that a JSON writer would refuse (an overlong form, a surrogate, past U+10FFFF) is not
// UTF-8: it is read as Latin-1. Well-formed UTF-8 is kept as it is.
TEST(Survey, OnlyWellFormedUtf8IsKept) {
  EXPECT_EQ(AsUtf8("\xC0\xBF"), "\xC3\x80\xC2\xBF");
  EXPECT_EQ(AsUtf8("\xED\xA0\x80"), "\xC3\xAD\xC2\xA0\xC2\x80");
  EXPECT_EQ(AsUtf8("\xF4\x90\x80\x80"), "\xC3\xB4\xC2\x90\xC2\x80\xC2\x80");
  EXPECT_EQ(AsUtf8("Temp \u00B0C \u20AC \U0001F600"), "Temp \u00B0C \u20AC \U0001F600");
}

TEST(Survey, TableWithoutAnIndexIsListedButNotDrafted) {
  const FileSurvey s = SurveyRecording(Shared("lab-pdc-rop/ROP_data_Akhtarmanesh_SWG.csv"));
  EXPECT_FALSE(s.has_index);
  // The byte order mark is not part of the first column's name.
  EXPECT_EQ(s.columns.front().name, "year");
  EXPECT_EQ(Column(s, "name").numbers, 0);
  EXPECT_GT(Column(s, "name").text, 0);
  try {
    DraftChannelMap(s);
    FAIL() << "drafted a map for a table";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--observations"));
  }
}

}  // namespace
}  // namespace drillkit::acquisition

namespace drillkit::acquisition {
namespace {

// The DIGGS conversion of the same .guh hole drafts the same map but for the depth's sign
// (positive downward in DIGGS); the LIM hole's shaft speed is taken for want of another.
TEST(Survey, DiggsDraftsAsItsGuhExport) {
  const auto d = Mapped(
      DraftChannelMap(SurveyRecording(Shared("diggs-geotech-mwd/orginal_3_11_B-2_diggs.xml"))));
  EXPECT_EQ(d.at(Quantity::kHoleDepth), std::make_tuple("Depth", "m", 1.0));
  EXPECT_EQ(d.at(Quantity::kRotarySpeed), std::make_tuple("RotationTool", "rpm", 1.0));
  EXPECT_EQ(d.at(Quantity::kFeedPressure), std::make_tuple("PressurePulldown", "bar", 1.0));
  EXPECT_EQ(d.at(Quantity::kPenetrationRate), std::make_tuple("RateOfPenetration", "cm/min", 1.0));
  const auto lim = Mapped(DraftChannelMap(
      SurveyRecording(Shared("diggs-geotech-mwd/LIM_59650240611100849D_diggs.xml"))));
  EXPECT_EQ(std::get<0>(lim.at(Quantity::kRotarySpeed)), "Shaft Rotational Speed");
  EXPECT_EQ(std::get<0>(lim.at(Quantity::kFeedPressure)), "Hydraulic Crowd Pressure");
  EXPECT_EQ(std::get<0>(lim.at(Quantity::kRotationPressure)), "Hydraulic Torque Pressure");
}

}  // namespace
}  // namespace drillkit::acquisition
