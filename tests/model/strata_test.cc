#include "model/strata.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/json_reader.h"
#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::model {
namespace {

using ::testing::HasSubstr;

TEST(Strata, ChapterEightColumnIsTheFiveLayersOfSection82) {
  const Strata strata =
      ReadStrataFile(testing::SourcePath("samples/strata/chapter8-five-layers.json"));
  const std::vector<std::string> order = {"bankston_fork_limestone", "sandy_shale",
                                          "anvil_rock_sandstone", "lawson_shale",
                                          "brereton_limestone"};
  ASSERT_EQ(strata.layers().size(), order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(strata.layers()[i].rock_id, order[i]);
    EXPECT_DOUBLE_EQ(strata.layers()[i].top_ft, static_cast<double>(i));
    EXPECT_DOUBLE_EQ(strata.layers()[i].bottom_ft, static_cast<double>(i + 1));
  }
  EXPECT_EQ(strata.LayerAt(0.0).rock_id, "bankston_fork_limestone");
  EXPECT_EQ(strata.LayerAt(0.999).rock_id, "bankston_fork_limestone");
  EXPECT_EQ(strata.LayerAt(1.0).rock_id, "sandy_shale");
  EXPECT_EQ(strata.LayerAt(4.5).rock_id, "brereton_limestone");
  EXPECT_EQ(strata.LayerAt(7.0).rock_id, "brereton_limestone");
  EXPECT_EQ(strata.LayerAt(-1.0).rock_id, "bankston_fork_limestone");
}

TEST(Strata, TestHoleHasTheThesisDepths) {
  const Strata strata =
      ReadStrataFile(testing::SourcePath("samples/strata/delta-mine-test-hole-140ft.json"));
  EXPECT_DOUBLE_EQ(strata.top_ft(), 0.0);
  EXPECT_DOUBLE_EQ(strata.bottom_ft(), 140.0);
  // Sections 4.4 and 5.3: Bankston Fork near 65 ft, the shales and Anvil Rock between 70 and
  // 90 ft in the order of borehole B3, Brereton near 115 ft.
  EXPECT_EQ(strata.LayerAt(65.0).rock_id, "bankston_fork_limestone");
  EXPECT_EQ(strata.LayerAt(71.0).rock_id, "sandy_shale");
  EXPECT_EQ(strata.LayerAt(78.0).rock_id, "anvil_rock_sandstone");
  EXPECT_EQ(strata.LayerAt(88.0).rock_id, "lawson_shale");
  EXPECT_EQ(strata.LayerAt(115.0).rock_id, "brereton_limestone");
  EXPECT_THAT(strata.description(), HasSubstr("APPROXIMATE"));
  const DrillModel model =
      ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  for (const Layer& layer : strata.layers()) EXPECT_TRUE(model.rocks.contains(layer.rock_id));
}

TEST(Strata, JsonRoundTrip) {
  const Strata strata({{0.0, 2.5, "a"}, {2.5, 4.0, "b"}}, "two layers");
  const Strata copy = StrataFromJson(StrataToJson(strata), "mem");
  ASSERT_EQ(copy.layers().size(), 2u);
  EXPECT_EQ(copy.layers()[1].rock_id, "b");
  EXPECT_DOUBLE_EQ(copy.layers()[1].top_ft, 2.5);
  EXPECT_EQ(copy.description(), "two layers");
}

std::string StrataErrorOf(const std::string& layers_json) {
  const std::string text = R"({"schema": "drillkit.strata/1", "layers": )" + layers_json + "}";
  try {
    StrataFromJson(ParseJson(text, "s.json"), "s.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// A layer in metres is the same layer in ft (0.3048 m to the foot, exact by definition);
// metres and feet mix between layers but not within one.
TEST(Strata, LayersInMetres) {
  const Strata strata = StrataFromJson(nlohmann::json::parse(R"({"schema": "drillkit.strata/1",
      "layers": [{"top_m": 0, "bottom_m": 3.048, "rock": "till"},
                 {"top_ft": 10, "bottom_ft": 20, "rock": "shale"}]})"),
                                       "s.json");
  EXPECT_DOUBLE_EQ(strata.layers()[0].bottom_ft, 10.0);
  EXPECT_EQ(strata.LayerAt(9.99).rock_id, "till");
  EXPECT_THAT(StrataErrorOf(R"([{"top_m": 0, "bottom_ft": 1, "rock": "a"}])"),
              HasSubstr("s.json: layers[0]: expected top_ft and bottom_ft or top_m and "
                        "bottom_m, not both"));
  EXPECT_THAT(StrataErrorOf(R"([{"top_m": 0, "rock": "a"}])"),
              HasSubstr("s.json: layers[0].bottom_m"));
}

TEST(BadStrata, Overlapping) {
  EXPECT_EQ(StrataErrorOf(R"([{"top_ft": 0, "bottom_ft": 2, "rock": "a"},
                              {"top_ft": 1.5, "bottom_ft": 3, "rock": "b"}])"),
            "s.json: layers[1]: overlaps the previous layer: top 1.5 ft is above its bottom 2 ft");
}

TEST(BadStrata, Unordered) {
  EXPECT_EQ(StrataErrorOf(R"([{"top_ft": 2, "bottom_ft": 3, "rock": "a"},
                              {"top_ft": 0, "bottom_ft": 2, "rock": "b"}])"),
            "s.json: layers[1]: layers out of order: top 0 ft lies above the previous layer's "
            "top 2 ft");
}

TEST(BadStrata, Gap) {
  EXPECT_EQ(StrataErrorOf(R"([{"top_ft": 0, "bottom_ft": 1, "rock": "a"},
                              {"top_ft": 1.25, "bottom_ft": 2, "rock": "b"}])"),
            "s.json: layers[1]: gap above this layer: the previous layer ends at 1 ft and this "
            "one starts at 1.25 ft");
}

TEST(BadStrata, EmptyOrInvertedLayer) {
  EXPECT_EQ(StrataErrorOf("[]"), "s.json: layers: expected at least one layer");
  EXPECT_THAT(StrataErrorOf(R"([{"top_ft": 3, "bottom_ft": 3, "rock": "a"}])"),
              HasSubstr("s.json: layers[0]: expected bottom_ft > top_ft"));
}

TEST(BadStrata, MissingRockAndWrongTypes) {
  EXPECT_EQ(StrataErrorOf(R"([{"top_ft": 0, "bottom_ft": 1}])"),
            "s.json: layers[0].rock: required key is missing");
  EXPECT_EQ(StrataErrorOf(R"([{"top_ft": "0", "bottom_ft": 1, "rock": "a"}])"),
            "s.json: layers[0].top_ft: expected a finite number, got the string \"0\"");
  EXPECT_EQ(StrataErrorOf(R"({"top_ft": 0})"),
            "s.json: layers: expected a JSON array, got a JSON object");
}

TEST(BadStrata, ConstructorRejectsInvalidColumns) {
  EXPECT_THROW(Strata({}), Error);
  EXPECT_THROW(Strata({{0.0, 1.0, "a"}, {0.5, 2.0, "b"}}), Error);
}

}  // namespace
}  // namespace drillkit::model
