#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <regex>
#include <sstream>

#include "core/csv.h"
#include "core/json_reader.h"
#include "sim/scenario_file.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::LineCount;
using testing::RunDrillkit;
using testing::SourcePath;

const std::string kModel = SourcePath("samples/models/delta-mine-1990.json");
const std::string kFig84 = SourcePath("samples/scenarios/fig8-4.json");

const std::string kFig83 = SourcePath("samples/scenarios/fig8-3.json");

// The time `drillkit simulate` prints for a run ("reached 5.00 ft in 76.9 s").
std::string ReachedIn(const std::string& out) {
  std::smatch match;
  const bool found = std::regex_search(out, match, std::regex("reached [0-9.]+ ft in ([0-9.]+) s"));
  return found ? match[1].str() : "";
}

// An ensemble evaluation reports the tuning set, the reporting set and the thesis on it; the
// report holds every run; each reporting run that missed is written as a plant and a scenario
// that `simulate --plant` runs again to the same time.
TEST(Tune, EnsembleReportsInAndOutOfSampleAndWritesTheMisses) {
  const testing::TempDir dir;
  const auto report = dir.path() / "costs.csv";
  const auto misses = dir.path() / "misses";
  const auto run = RunDrillkit({"tune",
                                "--model",
                                kModel,
                                "--scenarios",
                                kFig83,
                                "--kind",
                                "thesis",
                                "--gains",
                                "4000,500,50",
                                "--ensemble",
                                "3",
                                "--holdout",
                                "6",
                                "--perturb",
                                "rpm=20:130",
                                "--seed",
                                "2",
                                "--report",
                                report.string(),
                                "--write-misses",
                                misses.string(),
                                "--threads",
                                "2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Evaluated the thesis controller on 3 plants drawn around the "
                                 "model: 1 evaluation, 3 simulations"));
  EXPECT_THAT(run.out, HasSubstr("Tuning set: 3 plants (in-sample); reporting set: 6 other "
                                 "plants the tuning never saw (out-of-sample)"));
  for (const char* set : {"  tuning: met in ", "  reporting: met in ", "  thesis: met in "}) {
    EXPECT_THAT(run.out, HasSubstr(set));
  }
  std::ifstream in(report);
  CsvReader csv(in, report.string());
  std::vector<std::string> fields;
  ASSERT_TRUE(csv.Next(fields));
  ASSERT_EQ(fields.front(), "set");
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(fields.begin(), fields.end(), name) - fields.begin());
  };
  const std::size_t scenario = column("scenario"), drilled = column("drilled_s"),
                    meets = column("meets_targets"), missed = column("missed");
  std::map<std::string, int> rows;
  std::vector<std::string> expected_files;
  std::vector<std::pair<std::string, double>> missed_runs;
  while (csv.Next(fields)) {
    ++rows[fields[0]];
    if (fields[0] != "reporting" || fields[meets] == "1") continue;
    EXPECT_FALSE(fields[missed].empty());
    const std::string name = fields[scenario].substr(0, fields[scenario].find(':'));
    expected_files.push_back(name + ".plant.json");
    expected_files.push_back(name + ".scenario.json");
    missed_runs.emplace_back(name, std::stod(fields[drilled]));
  }
  EXPECT_EQ(rows, (std::map<std::string, int>{{"tuning", 3}, {"reporting", 6}, {"thesis", 6}}));
  ASSERT_FALSE(missed_runs.empty());  // the thesis's gains miss on most plants
  std::vector<std::string> written;
  for (const auto& entry : std::filesystem::directory_iterator(misses)) {
    written.push_back(entry.path().filename().string());
  }
  std::sort(written.begin(), written.end());
  std::sort(expected_files.begin(), expected_files.end());
  EXPECT_EQ(written, expected_files);
  for (const auto& [name, drilled_s] : missed_runs) {
    SCOPED_TRACE(name);
    const auto again = RunDrillkit({"simulate", "--model", kModel, "--plant",
                                    (misses / (name + ".plant.json")).string(), "--scenario",
                                    (misses / (name + ".scenario.json")).string()});
    ASSERT_EQ(again.exit_code, 0) << again.err;
    std::ostringstream time;
    time << std::fixed << std::setprecision(1) << drilled_s;
    EXPECT_EQ(ReachedIn(again.out), time.str());
  }
}

TEST(Tune, BadEnsembleOptionsAreOneLineExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--ensemble", "2", "--perturb", "K=0:1"},
        std::vector<std::string>{"--ensemble", "2", "--perturb", "tau=1"},
        std::vector<std::string>{"--holdout", "5"}, std::vector<std::string>{"--seed", "3"},
        std::vector<std::string>{"--ensemble", "0"}}) {
    std::vector<std::string> command = {"tune", "--model", kModel, "--scenarios",
                                        kFig83, "--gains", "1,2,3"};
    command.insert(command.end(), args.begin(), args.end());
    const auto run = RunDrillkit(command);
    EXPECT_EQ(run.exit_code, 2) << args[0] << ' ' << args[1];
    EXPECT_EQ(LineCount(run.err), 1) << run.err;
  }
  const auto bad = RunDrillkit({"tune", "--model", kModel, "--scenarios", kFig83, "--gains",
                                "1,2,3", "--ensemble", "2", "--perturb", "K=0:1"});
  EXPECT_THAT(bad.err, HasSubstr("--perturb: K: expected factors LOW:HIGH with 0 < LOW <= HIGH"));
}

// simulate --plant with the model itself runs as without it; --rpm holds the speed set-point.
TEST(Simulate, PlantAndRpmOptions) {
  const testing::TempDir dir;
  const auto plain = RunDrillkit({"simulate", "--model", kModel, "--scenario", kFig83});
  const auto same =
      RunDrillkit({"simulate", "--model", kModel, "--plant", kModel, "--scenario", kFig83});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out, same.out);
  const auto csv = dir.path() / "run.csv";
  const auto slow = RunDrillkit(
      {"simulate", "--model", kModel, "--scenario", kFig83, "--rpm", "60", "-o", csv.string()});
  ASSERT_EQ(slow.exit_code, 0) << slow.err;
  std::ifstream in(csv);
  CsvReader rows(in, csv.string());
  std::vector<std::string> fields;
  ASSERT_TRUE(rows.Next(fields));
  const auto at = static_cast<std::size_t>(std::find(fields.begin(), fields.end(), "rpm_setpoint") -
                                           fields.begin());
  int count = 0;
  while (rows.Next(fields)) {
    EXPECT_EQ(fields.at(at), "60");
    ++count;
  }
  EXPECT_GT(count, 100);
  // A plant without one of the scenario's rocks is named.
  std::string text = testing::ReadText(kModel);
  text.replace(text.find("\"sandy_shale\""), std::string("\"sandy_shale\"").size(),
               "\"other_shale\"");
  const std::string plant = dir.Write("plant.json", text);
  const auto missing =
      RunDrillkit({"simulate", "--model", kModel, "--plant", plant, "--scenario", kFig83});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(LineCount(missing.err), 1) << missing.err;
  EXPECT_THAT(missing.err,
              HasSubstr("plant.json: rocks: expected the scenario's rock 'sandy_shale'"));
}

TEST(Margins, PrintsTheTableAndWritesTheCsvAndHeatMap) {
  const testing::TempDir dir;
  const auto csv = dir.path() / "m.csv";
  const auto svg = dir.path() / "m.svg";
  const auto run = RunDrillkit({"margins", "--model", kModel, "--scenario", kFig84, "--rpm",
                                "30,130", "-o", csv.string(), "--plot", svg.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Stability margins of scenario fig8-4 (thesis controller)"));
  EXPECT_THAT(run.out, HasSubstr("unstable"));
  EXPECT_THAT(run.out, HasSubstr("open (feed at its limit)"));  // Bankston Fork at 30
  // Header and five rocks at two speeds.
  EXPECT_EQ(LineCount(testing::ReadText(csv)), 11);
  EXPECT_THAT(testing::ReadText(csv), HasSubstr("sandy_shale,30,rn,"));
  EXPECT_THAT(testing::ReadText(svg), HasSubstr("<svg"));
  EXPECT_THAT(testing::ReadText(svg), HasSubstr("Sandy Shale"));
}

TEST(Margins, BadInputIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const auto csv = (dir.path() / "m.csv").string();
  const auto negative = RunDrillkit(
      {"margins", "--model", kModel, "--scenario", kFig84, "--rpm", "30,-5", "-o", csv});
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_EQ(LineCount(negative.err), 1) << negative.err;
  const std::string bad = dir.Write("bad.json", R"({"schema": "drillkit.scenario/1"})");
  const auto missing = RunDrillkit({"margins", "--model", kModel, "--scenario", bad, "-o", csv});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(LineCount(missing.err), 1) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("bad.json"));
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"bad.json"}));
}

// Evaluating given gains on two scenarios of the grid; the tuned scenario written loads and
// carries the kind and gains.
TEST(Tune, EvaluatesGainsAndWritesTheScenario) {
  const testing::TempDir dir;
  const auto out = dir.path() / "tuned.json";
  const auto report = dir.path() / "costs.csv";
  const auto run = RunDrillkit(
      {"tune", "--model", kModel, "--scenarios",
       SourcePath("samples/scenarios/robust/sandy_shale-30.json"),
       SourcePath("samples/scenarios/robust/lawson_shale-to-brereton_limestone-75.json"), "--gains",
       "1705.8,536.6,323.1", "--template", SourcePath("samples/scenarios/fig8-3.json"), "-o",
       out.string(), "--report", report.string(), "--threads", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Evaluated the scheduled controller on 2 scenarios"));
  EXPECT_THAT(run.out, HasSubstr("met in 2 of 2 scenarios"));
  EXPECT_THAT(run.out, HasSubstr("Smallest margins: gain "));
  EXPECT_EQ(LineCount(testing::ReadText(report)), 3);
  const sim::Scenario tuned = sim::ReadScenarioFile(out.string());
  EXPECT_EQ(tuned.controller.kind, sim::ControllerKind::kScheduled);
  EXPECT_DOUBLE_EQ(tuned.controller.rn_loop.kp, 1705.8);
  EXPECT_DOUBLE_EQ(tuned.controller.rn_loop.kv, 323.1);
  EXPECT_EQ(tuned.strata.layers().size(), 5u);  // the strata path still resolves
}

TEST(Tune, SearchesOnAScenarioDirectory) {
  const testing::TempDir dir;
  std::ifstream in(SourcePath("samples/scenarios/robust/sandy_shale-30.json"));
  std::stringstream text;
  text << in.rdbuf();
  dir.Write("a.json", text.str());
  const auto run =
      RunDrillkit({"tune", "--model", kModel, "--scenarios", dir.path().string(), "--refine", "4"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(
      run.out,
      HasSubstr("Tuned the scheduled controller on 1 scenario: 52 evaluations, 52 simulations"));
}

TEST(Tune, BadInputIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const auto out = (dir.path() / "tuned.json").string();
  const std::string grid = SourcePath("samples/scenarios/robust/sandy_shale-30.json");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--gains", "1,2"}, std::vector<std::string>{"--gains", "1,-2,3"},
        std::vector<std::string>{"--kind", "fuzzy"}, std::vector<std::string>{"--threads", "0"}}) {
    std::vector<std::string> command = {"tune", "--model", kModel, "--scenarios", grid, "-o", out};
    command.insert(command.end(), args.begin(), args.end());
    const auto run = RunDrillkit(command);
    EXPECT_EQ(run.exit_code, 2) << args[0];
    EXPECT_EQ(LineCount(run.err), 1) << run.err;
  }
  const auto empty = dir.path() / "empty";
  std::filesystem::create_directory(empty);
  const auto none =
      RunDrillkit({"tune", "--model", kModel, "--scenarios", empty.string(), "-o", out});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("empty: directory: expected scenario files (*.json)"));
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"empty"}));
}

}  // namespace
}  // namespace drillkit::cli
