#include "core/json_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace drillkit {
namespace {

using ::testing::HasSubstr;

// The message a call throws, or "" when it does not throw an InputError.
template <typename F>
std::string InputErrorOf(F&& call) {
  try {
    call();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ParseJson, SyntaxErrorNamesFileLineAndColumn) {
  const std::string message =
      InputErrorOf([] { ParseJson("{\n  \"a\": 1,\n  \"b\": tru\n}", "m.json"); });
  EXPECT_THAT(message, HasSubstr("m.json: line 3, column"));
  EXPECT_THAT(message, HasSubstr("expected valid JSON"));
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(ParseJson, HugeExponentIsRejectedAsNonFinite) {
  EXPECT_EQ(InputErrorOf([] { ParseJson("{\n  \"k\": 1e999}", "m.json"); }),
            "m.json: line 2, column 8: expected a finite number, got 1e999");
}

TEST(ParseJson, KeyGivenTwiceNamesTheObjectAndBothMembers) {
  // nlohmann alone keeps the last "sandy_shale" and drops the first without a word.
  EXPECT_EQ(InputErrorOf([] {
              ParseJson(R"({"rocks": {"sandy_shale": {}, "limestone": {}, "sandy_shale": {}}})",
                        "m.json");
            }),
            "m.json: rocks: expected each key once, got \"sandy_shale\" as member 1 and member 3");
  EXPECT_EQ(InputErrorOf([] {
              ParseJson(R"({"layers": [{"rock": "a"}, {"rock": "b", "top_ft": 1, "rock": "c"}]})",
                        "s.json");
            }),
            "s.json: layers[1]: expected each key once, got \"rock\" as member 1 and member 3");
  EXPECT_EQ(InputErrorOf([] { ParseJson(R"({"a": [1, {"b": 2}], "c": {"b": 3}})", "ok.json"); }),
            "");
}

TEST(ParseJson, DocumentOverTheLimitIsRefusedBeforeParsing) {
  const std::string huge(kMaxJsonBytes + 1, ' ');
  EXPECT_THAT(InputErrorOf([&] { ParseJson(huge, "big.json"); }),
              HasSubstr("big.json: expected a JSON document of at most 16777216 bytes"));
}

TEST(JsonNode, MissingKeyNamesTheFullPath) {
  const nlohmann::json document = ParseJson(R"({"a": {"b": {}}})", "f.json");
  const JsonNode root(document, "f.json");
  EXPECT_EQ(InputErrorOf([&] { root.At("a").At("b").At("c"); }),
            "f.json: a.b.c: required key is missing");
}

TEST(JsonNode, WrongTypeSaysWhatWasFound) {
  const nlohmann::json document = ParseJson(R"({"k": "1.5"})", "f.json");
  const JsonNode root(document, "f.json");
  EXPECT_EQ(InputErrorOf([&] { root.At("k").Number(); }),
            "f.json: k: expected a finite number, got the string \"1.5\"");
}

TEST(JsonNode, RangesAreChecked) {
  const nlohmann::json document = ParseJson(R"({"zero": 0, "neg": -1, "six": 6})", "f.json");
  const JsonNode root(document, "f.json");
  EXPECT_THAT(InputErrorOf([&] { root.At("zero").PositiveNumber(); }),
              HasSubstr("expected a positive number, got 0"));
  EXPECT_THAT(InputErrorOf([&] { root.At("neg").NonNegativeNumber(); }),
              HasSubstr("expected a number >= 0, got -1"));
  EXPECT_THAT(InputErrorOf([&] { root.At("six").NumberInHalfOpen(0.0, 5.0); }),
              HasSubstr("expected a number in (0, 5], got 6"));
  EXPECT_EQ(root.At("zero").NonNegativeNumber(), 0.0);
}

TEST(JsonNode, ArrayElementsCarryTheirIndex) {
  const nlohmann::json document = ParseJson(R"({"list": [1, 2, "x"]})", "f.json");
  const JsonNode root(document, "f.json");
  double sum = 0.0;
  EXPECT_THAT(InputErrorOf([&] {
                root.At("list").ForEachElement([&](const JsonNode& n) { sum += n.Number(); });
              }),
              HasSubstr("f.json: list[2]: expected a finite number"));
  EXPECT_EQ(sum, 3.0);
}

TEST(JsonNode, UnknownKeyIsNamed) {
  const nlohmann::json document = ParseJson(R"({"zeta": 1, "zeat": 2})", "f.json");
  const JsonNode root(document, "f.json");
  EXPECT_THAT(InputErrorOf([&] { root.ExpectOnlyKeys({"zeta"}); }),
              HasSubstr("f.json: zeat: unknown key (expected one of: zeta)"));
}

TEST(JsonNode, SchemaKindAndMajorVersion) {
  const auto check = [](const std::string& schema) {
    const nlohmann::json document = {{"schema", schema}};
    return JsonNode(document, "f.json").CheckSchema("model", 1);
  };
  EXPECT_EQ(check("drillkit.model/1"), 0);
  EXPECT_EQ(check("drillkit.model/1.3"), 3);
  EXPECT_THAT(InputErrorOf([&] { check("drillkit.model/2"); }),
              HasSubstr("f.json: schema: unsupported major version 2"));
  EXPECT_THAT(InputErrorOf([&] { check("drillkit.strata/1"); }),
              HasSubstr("expected the schema \"drillkit.model/1\""));
  EXPECT_THAT(InputErrorOf([&] { check("drillkit.model/one"); }),
              HasSubstr("expected a version like"));
}

}  // namespace
}  // namespace drillkit
