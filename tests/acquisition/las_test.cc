// LAS 1.2/2.0: the CWLS specification examples and lasio's parser edge cases, in
// ../shared/data/public/lasio-las/. Expected values are read off the files themselves.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "acquisition/sources.h"
#include "core/error.h"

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

TEST(Las, Las3IsRefusedClearly) {
  for (const std::string name :
       {"standards_examples/3.0_sample_3.0.las", "standards_examples/3.0_sample_las3.0_spec.las",
        "edge_cases/3.0_las-30a-revised-2010.las", "edge_cases/3.0_sample_3.0_tab_dlm.las"}) {
    SCOPED_TRACE(name);
    EXPECT_THAT([&] { OpenLas(Las(name), {}); },
                ::testing::ThrowsMessage<InputError>(
                    HasSubstr("is not supported (drillkit reads LAS 1.2 and 2.0)")));
  }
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

// Edge cases that must fail, each with a message naming the file and the place.
TEST(LasEdgeCases, FailClearly) {
  struct Case {
    const char* file;
    const char* message;
  };
  const Case cases[] = {
      {"not_a_las_file.las", "expected a LAS file"},
      {"excess_curves.las", "expected 6 values, one per curve of ~C, got 4"},
      // Run-on numbers ("7.020101130.188") merge two values: the line comes up short.
      {"null_policy_runon.las", "line 33: expected 7 values, one per curve of ~C, got 6"},
      // A TIME curve in HHMMSS as the index.
      {"data_characters.las", "~C TIME: expected the index curve in a length or time unit"},
      {"index_null.las", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = Las(std::string("edge_cases/") + c.file);
    if (std::string(c.message).empty()) {
      // index_null: a step whose index is the NULL value is dropped, the rest read.
      EXPECT_GT(ReadLas(path).index.size(), 0u);
      continue;
    }
    try {
      ReadLas(path);
      ADD_FAILURE() << "read without error";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(path + ": "));
      EXPECT_THAT(error.what(), HasSubstr(c.message));
    }
  }
}

}  // namespace
}  // namespace drillkit::acquisition
