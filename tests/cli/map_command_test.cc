// First contact with third-party files: every log in ../shared/data/public is inspected
// without a map, its map drafted, and the draft read back unedited by inspect --channels.
// Files drillkit cannot read are listed here with the reason, so a file added to the folder
// is either read or said not to be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "acquisition/survey.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;

std::filesystem::path PublicData() {
  return std::filesystem::path(DRILLKIT_SHARED_DIR) / "data/public";
}

// Files that are not logs at all: documentation, licences, and formats drillkit has no reader
// for (netCDF, the LIM zip, JSON sidecars of the upstream project).
bool NotALog(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::string extension = path.extension().string();
  return extension == ".md" || name.rfind("LICENSE", 0) == 0 || extension == ".json" ||
         extension == ".nc" || extension == ".bor";
}

// Logs drillkit refuses, with what its one-line error says.
const std::map<std::string, std::string>& Refused() {
  static const std::map<std::string, std::string> refused = {
      {"not_a_las_file.las", "expected a LAS file"},
      // LIM's own description of the hole, not a DIGGS document (its data are the netCDF).
      {"LIM_59650240611100849D_description.xml", "expected a DIGGS document (root element Diggs)"},
  };
  return refused;
}

// Tables whose rows are not a log: listed by inspect, no map drafted.
const std::set<std::string>& Tables() {
  static const std::set<std::string> tables = {"Description.csv", "ROP_data_Akhtarmanesh_SWG.csv"};
  return tables;
}

// The line of the listing that starts with a column's name.
std::string RowOf(const std::string& listing, const std::string& name) {
  std::istringstream lines(listing);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(name + " ", 0) == 0) return line;
  }
  return "";
}

TEST(MapDraft, EveryPublicLogIsInspectedDraftedAndReadBack) {
  const testing::TempDir dir;
  int read = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(PublicData())) {
    if (!entry.is_regular_file() || NotALog(entry.path())) continue;
    const std::string log = entry.path().string();
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const auto inspect = RunDrillkit({"inspect", log});
    if (const auto it = Refused().find(name); it != Refused().end()) {
      EXPECT_EQ(inspect.exit_code, 2);
      EXPECT_EQ(testing::LineCount(inspect.err), 1);
      EXPECT_THAT(inspect.err, HasSubstr(it->second));
      continue;
    }
    ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
    // Every column is listed, with its unit where the file gives one.
    const acquisition::FileSurvey survey = acquisition::SurveyRecording(log);
    for (const acquisition::ColumnSurvey& column : survey.columns) {
      const std::string row = RowOf(inspect.out, column.name.empty() ? "(no name)" : column.name);
      ASSERT_FALSE(row.empty()) << column.name;
      if (!column.unit.empty()) {
        EXPECT_THAT(row, HasSubstr(" " + column.unit + " ")) << row;
      }
    }
    const std::string map = (dir.path() / (name + ".channels.json")).string();
    const auto draft = RunDrillkit({"map", "draft", log, "-o", map});
    if (Tables().count(name)) {
      EXPECT_EQ(draft.exit_code, 2);
      EXPECT_THAT(draft.err, HasSubstr("fit --observations"));
      EXPECT_FALSE(std::filesystem::exists(map));
      continue;
    }
    ASSERT_EQ(draft.exit_code, 0) << draft.err;
    EXPECT_THAT(draft.out, HasSubstr("Wrote " + map));
    const auto again = RunDrillkit({"inspect", log, "--channels", map});
    EXPECT_EQ(again.exit_code, 0) << again.err;
    ++read;
  }
  // 4 Volve, 4 .guh, 2 DIGGS XML, the LIM CSV, 3 actuator logs and 36 of the 37 LAS files.
  EXPECT_EQ(read, 50);
}

TEST(MapDraft, ToStandardOutputAndNeverOverAMap) {
  const testing::TempDir dir;
  const std::string log = dir.Write("hole.csv", "time_s,WOB klbf\n0,1\n1,2\n");
  const auto out = RunDrillkit({"map", "draft", log, "-o", "-"});
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_THAT(out.out, HasSubstr("\"schema\": \"drillkit.channels/1\""));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "hole.channels.json"));
  // Without -o the sidecar; a second time it is refused, and --force replaces it.
  ASSERT_EQ(RunDrillkit({"map", "draft", log}).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "hole.channels.json"));
  const auto twice = RunDrillkit({"map", "draft", log});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_EQ(testing::LineCount(twice.err), 1);
  EXPECT_THAT(twice.err, HasSubstr("a channel map is already there"));
  EXPECT_EQ(RunDrillkit({"map", "draft", log, "--force"}).exit_code, 0);
  // The sidecar now lets inspect read the log through it.
  const auto inspect = RunDrillkit({"inspect", log});
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_THAT(inspect.out, HasSubstr("weight_on_bit"));
  EXPECT_THAT(inspect.out, HasSubstr("1 mapped"));
}

TEST(MapDraft, MissingFileIsOneLine) {
  const auto run = RunDrillkit({"map", "draft", "/no/such/log.csv"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1);
  EXPECT_THAT(run.err, HasSubstr("/no/such/log.csv: no such file"));
}

}  // namespace
}  // namespace drillkit::cli

namespace drillkit::cli {
namespace {

// observe ... -o - | fit --observations - -o -: the data on standard output, the reports on
// standard error, and the model the same as from the files.
TEST(StandardStreams, ObserveIntoFitThroughAPipe) {
  const testing::TempDir dir;
  const std::string model = testing::SourcePath("samples/models/delta-mine-1990.json");
  const auto observe =
      RunDrillkit({"observe", testing::SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                   "--strata", testing::SourcePath("samples/strata/synthetic-test-bench.json"),
                   "--model", model, "-o", "-"});
  ASSERT_EQ(observe.exit_code, 0) << observe.err;
  EXPECT_EQ(observe.out.rfind("log,state,", 0), 0u) << observe.out.substr(0, 80);
  EXPECT_THAT(observe.err, HasSubstr("Wrote standard output"));
  const std::string table = dir.Write("obs.csv", observe.out);
  const auto piped = RunDrillkit({"fit", "--observations", "-", "--base", model, "-o", "-"}, table);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  const std::string fitted = dir.Write("piped.json", piped.out);
  EXPECT_EQ(RunDrillkit({"model", "check", fitted}).exit_code, 0);
  EXPECT_THAT(piped.out, HasSubstr("\"standard input sha256:"));
  // The report names the copy of standard input as standard input, never its scratch path.
  EXPECT_THAT(piped.err, HasSubstr("standard input: "));
  EXPECT_THAT(piped.err, ::testing::Not(HasSubstr("drillkit-standard-input")));
  const std::string file_model = (dir.path() / "file.json").string();
  ASSERT_EQ(
      RunDrillkit({"fit", "--observations", table, "--base", model, "-o", file_model}).exit_code,
      0);
  const auto rocks_of = [](const std::string& text) {
    return nlohmann::json::parse(text).at("rocks");
  };
  EXPECT_EQ(rocks_of(piped.out), rocks_of(testing::ReadText(file_model)));
}

TEST(StandardStreams, ErrorsNameStandardInputAndItIsReadOnce) {
  const testing::TempDir dir;
  const std::string junk = dir.Write("junk.csv", "junk\n");
  const auto fit = RunDrillkit({"fit", "--observations", "-"}, junk);
  EXPECT_EQ(fit.exit_code, 2);
  EXPECT_EQ(testing::LineCount(fit.err), 1);
  EXPECT_THAT(fit.err, HasSubstr("drillkit: standard input: header: expected a column"));
  const auto twice = RunDrillkit({"fit", "--observations", "-", "--base", "-"}, junk);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_THAT(twice.err, HasSubstr("expected standard input once"));
  // A model from standard input is checked as a file would be.
  const auto check = RunDrillkit({"model", "check", "-"},
                                 testing::SourcePath("samples/models/delta-mine-1990.json"));
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("table 5.1"));
  // An output that is not a text format cannot go to standard output.
  const auto plot = RunDrillkit(
      {"simulate", "--model", testing::SourcePath("samples/models/delta-mine-1990.json"),
       "--scenario", testing::SourcePath("samples/scenarios/fig8-3.json"), "--plot", "-"});
  EXPECT_EQ(plot.exit_code, 2);
}

}  // namespace
}  // namespace drillkit::cli

namespace drillkit::cli {
namespace {

// Every command's --help ends with an example and the exit codes; the manual page and the
// completion are generated from the same commands.
TEST(Help, EveryCommandHasAnExampleAndTheExitCodes) {
  for (const std::string command :
       {"model check", "strata check", "simulate",  "synth",      "inspect",
        "map draft",   "filter-info",  "derive",    "observe",    "spectrum",
        "fit",         "validate",     "batch",     "merge",      "report",
        "margins",     "tune",         "recognize", "completion", "man"}) {
    SCOPED_TRACE(command);
    std::vector<std::string> args;
    std::istringstream words(command);
    for (std::string word; words >> word;) args.push_back(word);
    args.push_back("--help");
    const auto run = RunDrillkit(args);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("Example:\n  drillkit " + command));
    EXPECT_THAT(run.out, HasSubstr("Exit codes: 0 success; 1 internal error"));
  }
  const auto man = RunDrillkit({"man"});
  ASSERT_EQ(man.exit_code, 0);
  EXPECT_THAT(man.out, HasSubstr(".SS drillkit map draft"));
  EXPECT_THAT(man.out, HasSubstr(".SH EXIT STATUS"));
}

TEST(Help, BashCompletionCompletesCommandsAndOptions) {
  const testing::TempDir dir;
  const std::string script = (dir.path() / "drillkit.bash").string();
  ASSERT_EQ(RunDrillkit({"completion", "bash", "-o", script}).exit_code, 0);
  const std::string probe = dir.Write(
      "probe.sh",
      "source " + script +
          "\nCOMP_WORDS=(drillkit ma); COMP_CWORD=1; _drillkit; echo \"${COMPREPLY[*]}\"\n"
          "COMP_WORDS=(drillkit fit --obs); COMP_CWORD=2; _drillkit; echo \"${COMPREPLY[*]}\"\n");
  const std::string out = (dir.path() / "out").string();
  ASSERT_EQ(std::system(("bash " + probe + " >" + out).c_str()), 0);
  EXPECT_EQ(testing::ReadText(out), "map margins man\n--observations\n");
  EXPECT_EQ(RunDrillkit({"completion", "fish"}).exit_code, 2);
}

}  // namespace
}  // namespace drillkit::cli
