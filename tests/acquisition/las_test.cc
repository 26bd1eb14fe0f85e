// LAS 1.2/2.0/3.0: the CWLS specification examples and lasio's parser edge cases, in
// ../shared/data/public/lasio-las/. Expected values are read off the files themselves.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "acquisition/sources.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::acquisition {
namespace {

using ::testing::HasSubstr;

std::string Las(const std::string& relative) {
  return (std::filesystem::path(DRILLKIT_SHARED_DIR) / "data/public/lasio-las" / relative).string();
}

struct Log {
  SourceInfo info;
  std::vector<double> index;
  std::vector<double> values;  // rows x curves read
};

// Reads every curve of the log but the index.
Log ReadLas(const std::string& path, std::vector<std::string> curves = {}) {
  if (curves.empty()) curves = OpenLas(path, {})->info().column_names;
  auto source = OpenLas(path, curves);
  Log log;
  log.info = source->info();
  std::vector<double> values, index;
  while (source->Read(7, values, index) > 0) {
    log.index.insert(log.index.end(), index.begin(), index.end());
    log.values.insert(log.values.end(), values.begin(), values.end());
  }
  return log;
}

TEST(Las, SpecificationSamplesUnwrapped) {
  for (const std::string name :
       {"1.2_sample.las", "1.2_sample_curve_api.las", "2.0_sample_2.0.las"}) {
    SCOPED_TRACE(name);
    const Log log = ReadLas(Las("standards_examples/" + name));
    ASSERT_EQ(log.info.channels, 7);
    ASSERT_EQ(log.index.size(), 3u);
    EXPECT_TRUE(log.info.depth_indexed);
    // 1670.000 123.450 2550.000 0.450 123.450 123.450 110.200 105.600 (m).
    EXPECT_NEAR(log.index[0], 1670.0 / 0.3048, 1e-9);
    EXPECT_NEAR(log.index[1], 1669.875 / 0.3048, 1e-9);
    EXPECT_DOUBLE_EQ(log.values[0], 123.45);
    EXPECT_DOUBLE_EQ(log.values[1], 2550.0);
    EXPECT_DOUBLE_EQ(log.values[6], 105.6);
  }
}

TEST(Las, SpecificationSamplesMinimal) {
  for (const std::string name : {"1.2_sample_minimal.las", "2.0_sample_2.0_minimal.las"}) {
    SCOPED_TRACE(name);
    const Log log = ReadLas(Las("standards_examples/" + name));
    ASSERT_EQ(log.info.channels, 7);
    EXPECT_NEAR(log.index[0], 635.0 / 0.3048, 1e-9);
    EXPECT_DOUBLE_EQ(log.values[0], 2256.0);
    EXPECT_DOUBLE_EQ(log.values[6], 123.4);
  }
}

// The wrapped examples: the depth on its own line, then the curves over several lines; the
// NULL value -999.25 reads as NaN.
TEST(Las, SpecificationSamplesWrapped) {
  for (const std::string name : {"1.2_sample_wrapped.las", "2.0_sample_2.0_wrapped.las"}) {
    SCOPED_TRACE(name);
    const Log log = ReadLas(Las("standards_examples/" + name));
    EXPECT_THAT(log.info.format, HasSubstr("wrapped"));
    ASSERT_GE(log.index.size(), 2u);
    EXPECT_NEAR(log.index[0], 910.0 / 0.3048, 1e-9);
    EXPECT_NEAR(log.index[1], 909.875 / 0.3048, 1e-9);
    EXPECT_TRUE(std::isnan(log.values[0]));  // -999.2500
    EXPECT_DOUBLE_EQ(log.values[1], 2692.7075);
    EXPECT_EQ(log.values.size(), log.index.size() * static_cast<std::size_t>(log.info.channels));
  }
}

TEST(Las, TimeIndexedSample) {
  const Log log = ReadLas(Las("standards_examples/2.0_sample_2.0_based.las"));
  EXPECT_FALSE(log.info.depth_indexed);
  EXPECT_NEAR(log.info.sample_rate_hz, 1.0 / 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(log.index[1], 0.3);
  EXPECT_DOUBLE_EQ(log.values[0], 0.2125);
}

// LAS 3.0: the log's definition and data sections, comma or tab delimited; the other data
// sets (core, tops, ...) are skipped. The values are the spec's own rows.
TEST(Las, Las3LogDataRead) {
  for (const std::string name :
       {"standards_examples/3.0_sample_las3.0_spec.las", "edge_cases/3.0_las-30a-revised-2010.las",
        "edge_cases/3.0_sample_3.0_tab_dlm.las"}) {
    SCOPED_TRACE(name);
    const auto names = OpenLas(Las(name), {})->info().column_names;
    ASSERT_EQ(names.size(), 14u);
    EXPECT_EQ(names[8], "CDES");
    EXPECT_EQ(names[9], "NMR[1]");
    const Log log = ReadLas(Las(name), {"DT", "YME", "NMR[5]"});
    ASSERT_EQ(log.index.size(), 3u);
    EXPECT_NEAR(log.index[2], 1669.750 / 0.3048, 1e-9);
    EXPECT_DOUBLE_EQ(log.values[0], 123.45);
    EXPECT_DOUBLE_EQ(log.values[1], 1.45e12);
    EXPECT_DOUBLE_EQ(log.values[2], 13.0);
    EXPECT_DOUBLE_EQ(log.values[3 * 2 + 1], 2.85e12);
    // The text curve is refused by name when asked for as a number.
    EXPECT_THAT([&] { ReadLas(Las(name), {"CDES"}); },
                ::testing::ThrowsMessage<InputError>(
                    HasSubstr("expected a number, got \"DOLOMITE WI/VUGS\"")));
  }
  // The 3.0 sample without a data section: its curves, no rows.
  EXPECT_TRUE(ReadLas(Las("standards_examples/3.0_sample_3.0.las"), {"DT"}).index.empty());
}

// Edge cases that must read, with what each must give.
TEST(LasEdgeCases, ReadCorrectly) {
  {
    const Log log = ReadLas(Las("edge_cases/2.0_sample_2.0_tab_dlm.las"));
    EXPECT_DOUBLE_EQ(log.values[0], 123.45);
  }
  {
    const Log log = ReadLas(Las("edge_cases/2.0_sample_2.0_wrong_stop_value.las"));
    EXPECT_EQ(log.index.size(), 3u);  // the data decide, not STOP
  }
  // A blank line inside the header; the file has only its index curve and no data rows.
  {
    const Log log = ReadLas(Las("edge_cases/blank_line.las"));
    EXPECT_THAT(log.info.format, HasSubstr("LAS 2.0"));
    EXPECT_TRUE(log.index.empty());
  }
  {
    const Log log = ReadLas(Las("edge_cases/comma_decimal_mark.las"));
    EXPECT_DOUBLE_EQ(log.values[0], 123.45);
  }
  {
    const Log log = ReadLas(Las("edge_cases/sample_bracketed_units.las"));
    EXPECT_EQ(log.info.column_units[0], "US/M");
  }
  {
    const Log log = ReadLas(Las("edge_cases/mnemonic_duplicate.las"));
    EXPECT_THAT(log.info.column_names, ::testing::Contains("SFLU:1"));
    EXPECT_THAT(log.info.column_names, ::testing::Contains("SFLU:2"));
  }
  {
    const Log log = ReadLas(Las("edge_cases/null_policy_-999.25.las"));
    EXPECT_TRUE(
        std::any_of(log.values.begin(), log.values.end(), [](double v) { return std::isnan(v); }));
  }
  for (const std::string name : {"null_policy_ERR.las", "null_policy_dashes.las"}) {
    SCOPED_TRACE(name);
    const Log log = ReadLas(Las("edge_cases/" + name));
    EXPECT_TRUE(
        std::any_of(log.values.begin(), log.values.end(), [](double v) { return std::isnan(v); }));
  }
  {
    const Log log = ReadLas(Las("edge_cases/sample_rev.las"));
    ASSERT_GE(log.index.size(), 2u);
    EXPECT_NE(log.index[0], log.index[1]);
  }
  EXPECT_TRUE(ReadLas(Las("edge_cases/header_only.las")).index.empty());        // no ~A at all
  EXPECT_TRUE(ReadLas(Las("edge_cases/missing_a_section.las")).index.empty());  // an empty ~A
  EXPECT_GT(ReadLas(Las("edge_cases/encodings_cp1252.las")).index.size(), 0u);
  EXPECT_EQ(ReadLas(Las("edge_cases/encodings_utf16le.las")).index.size(),
            ReadLas(Las("edge_cases/encodings_cp1252.las")).index.size());
  EXPECT_GT(ReadLas(Las("edge_cases/non-standard-header-section.las")).index.size(), 0u);
  EXPECT_GT(ReadLas(Las("edge_cases/sparse_curves.las")).index.size(), 0u);
  EXPECT_GT(ReadLas(Las("edge_cases/multi_channel.las")).index.size(), 0u);
  EXPECT_GT(ReadLas(Las("edge_cases/duplicate_step.las")).index.size(), 0u);
  // String data: the numeric curves read when only they are asked for.
  const Log numeric = ReadLas(Las("edge_cases/sample_str_in_data.las"), {"RHOB_INT", "NPHI_FLOAT"});
  EXPECT_DOUBLE_EQ(numeric.values[0], 2550.0);
}

// The files lasio's own tests and documentation say how to read, read as lasio reads them
// (its numbers); the one it refuses, refused. Each warning drillkit gives is where lasio warns.
TEST(LasEdgeCases, AsLasioReadsThem) {
  const auto nan = [](double v) { return std::isnan(v); };
  {  // lasio test_excess_curves: 6 curves, ROP and TEMP without data, 2 rows.
    auto source = OpenLas(Las("edge_cases/excess_curves.las"), {"Gamma", "ROP", "TEMP"});
    std::vector<double> values, index;
    ASSERT_EQ(source->Read(10, values, index), 2u);
    EXPECT_DOUBLE_EQ(values[0], 57.011);
    EXPECT_DOUBLE_EQ(values[3], 57.011);
    EXPECT_TRUE(nan(values[1]) && nan(values[2]) && nan(values[4]) && nan(values[5]));
    ASSERT_EQ(source->warnings().size(), 1u);
    EXPECT_THAT(source->warnings()[0], HasSubstr("ROP, TEMP have no data"));
  }
  {  // lasio's documentation, "Handling run-on numbers": C04 and C05 of null_policy_runon.las.
    auto source = OpenLas(Las("edge_cases/null_policy_runon.las"), {"C04", "C05"});
    std::vector<double> values, index;
    ASSERT_EQ(source->Read(10, values, index), 5u);
    const std::vector<double> c04 = {values[0], values[2], values[4], values[6], values[8]};
    const std::vector<double> c05 = {values[1], values[3], values[5], values[7], values[9]};
    EXPECT_DOUBLE_EQ(c04[0], 9.207);
    EXPECT_TRUE(nan(c04[1]) && nan(c05[1]) && nan(c04[3]) && nan(c05[3]));
    EXPECT_DOUBLE_EQ(c04[2], 7.33);
    EXPECT_DOUBLE_EQ(c05[2], -19508.961);
    EXPECT_DOUBLE_EQ(c05[4], 4182.679);
    ASSERT_EQ(source->warnings().size(), 1u);
    EXPECT_THAT(source->warnings()[0], HasSubstr("line 33: values run together"));
  }
  {  // lasio test_data_characters: the TIME index is a time of day, DEPT and the gamma numbers.
    const Log log = ReadLas(Las("edge_cases/data_characters.las"), {"DEPT", "ARC_GR_UNC_RT"});
    EXPECT_FALSE(log.info.depth_indexed);
    EXPECT_EQ(log.index, (std::vector<double>{0.0, 1.0}));
    EXPECT_EQ(log.values, (std::vector<double>{1500.2435, 126.56, 1500.3519, 126.56}));
  }
  {  // lasio test_index_null_issue227: the index is never the NULL value, DT[0] is.
    const Log log = ReadLas(Las("edge_cases/index_null.las"), {"DT"});
    ASSERT_EQ(log.index.size(), 3u);
    EXPECT_NEAR(log.index[1], 999.25 / 0.3048, 1e-9);
    EXPECT_TRUE(nan(log.values[0]));
  }
  {  // lasio test_comma_decimal_mark_data: SFLU[1] == 123.42.
    const Log log = ReadLas(Las("edge_cases/comma_decimal_mark.las"), {"SFLU"});
    EXPECT_DOUBLE_EQ(log.values[1], 123.42);
  }
  // lasio test_not_a_las_file: lasio raises (KeyError), drillkit names the file and line.
  EXPECT_THAT([] { ReadLas(Las("edge_cases/not_a_las_file.las")); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("not_a_las_file.las: line 1: expected a LAS file")));
}

// Every LAS file of the folder is read (the refused one is above): a new file is noticed.
TEST(LasEdgeCases, EveryFileReads) {
  int read = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(Las(""))) {
    if (entry.path().extension() != ".las") continue;
    if (entry.path().filename() == "not_a_las_file.las") continue;
    SCOPED_TRACE(entry.path().string());
    auto source = OpenLas(entry.path().string(),
                          OpenLas(entry.path().string(), {})->info().column_names, true);
    std::vector<double> values, index;
    while (source->Read(100, values, index) > 0) {
    }
    ++read;
  }
  EXPECT_EQ(read, 36);
}

// A curve the log lacks is named with the nearest mnemonic.
TEST(LasEdgeCases, MissingCurveSuggestsTheNearest) {
  EXPECT_THAT([] { OpenLas(Las("standards_examples/2.0_sample_2.0.las"), {"ILDD"}); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("~C: expected a curve \"ILDD\"; did you mean \"ILD\"")));
}

// A NULL value that is not a number would let the nulls be averaged in as values.
TEST(LasEdgeCases, UnparsableNullIsRefusedWithItsLine) {
  const testing::TempDir dir;
  const std::string path = dir.Write("null.las",
                                     "~V\nVERS. 2.0 :\nWRAP. NO :\n~W\nNULL. none : NULL VALUE\n"
                                     "~C\nDEPT.M :\nROP.M/H :\n~A\n1 80\n2 -999.25\n");
  EXPECT_THAT(
      [&] { OpenLas(path, {"ROP"}); },
      ::testing::ThrowsMessage<InputError>(HasSubstr(
          "null.las: line 5 (~W NULL): expected a number for the NULL value, got \"none\"")));
}

}  // namespace
}  // namespace drillkit::acquisition
