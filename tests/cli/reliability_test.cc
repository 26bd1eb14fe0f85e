// Absurd but well-formed input, through every subcommand that reads it: each case exits 2 with
// one line naming the file, the place and the bound (or gives the right result where the
// input is valid), leaves nothing behind, and stays within 200 MB (not checked under the
// sanitizers, whose shadow memory is not the program's). The wall time of each case is
// printed, not asserted; a case still running after 120 s is killed and fails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;
using Json = nlohmann::json;

Json ReadJson(const std::string& path) {
  return Json::parse(testing::ReadText(path));
}

// The inputs every case draws on, written once into one folder.
class Inputs {
 public:
  Inputs() {
    model_ = ReadJson(SourcePath("samples/models/delta-mine-1990.json"));
    scenario_ = ReadJson(SourcePath("samples/scenarios/fig8-3.json"));
    scenario_["strata"] = SourcePath("samples/strata/chapter8-five-layers.json");
    scenario_["stop"] = {{"time_s", 2.0}};
    Write("model.json", model_);
    Write("scenario.json", scenario_);
    dir_.Write("log.channels.json", R"({"schema": "drillkit.channels/1",
      "csv": {"index_column": "time_s"},
      "channels": [{"column": "W", "quantity": "feed_pressure", "unit": "psi"},
                   {"column": "N", "quantity": "rotary_speed", "unit": "rpm"},
                   {"column": "head", "quantity": "head_position", "unit": "ft"}]})");
  }

  const testing::TempDir& dir() const { return dir_; }
  std::string Path(const std::string& name) const { return (dir_.path() / name).string(); }
  std::string Write(const std::string& name, const Json& document) const {
    return dir_.Write(name, document.dump(2));
  }
  // The sample model with one value changed at a JSON pointer.
  std::string Model(const std::string& name, const std::string& pointer, const Json& value) const {
    Json model = model_;
    model[Json::json_pointer(pointer)] = value;
    return Write(name, model);
  }
  // `drillkit synth` of the sample model and test bench through `protocol`.
  std::vector<std::string> Synth(const std::string& name, const Json& protocol) const {
    return {"synth",
            "--model",
            Path("model.json"),
            "--strata",
            SourcePath("samples/strata/synthetic-test-bench.json"),
            "--protocol",
            Write(name, protocol),
            "-o",
            Path(name + ".flac")};
  }
  // A file of `head`, `count` MiB of `fill`, and `tail`: a huge file in one line.
  std::string Huge(const std::string& name,
                   const std::string& head,
                   char fill,
                   int count,
                   const std::string& tail) const {
    std::ofstream out(Path(name));
    out << head;
    const std::string block(1 << 20, fill);
    for (int i = 0; i < count; ++i) out << block;
    out << tail;
    return Path(name);
  }
  std::string Scenario(const std::string& name,
                       const std::string& pointer,
                       const Json& value) const {
    Json scenario = scenario_;
    scenario[Json::json_pointer(pointer)] = value;
    return Write(name, scenario);
  }
  // A CSV log at 10 Hz, with its map beside it: `rows` rows, then `last` as the final row.
  std::string Log(const std::string& name, int rows, const std::string& last) const {
    std::string text = "time_s,W,N,head\n";
    for (int i = 0; i < rows; ++i) {
      text += std::to_string(0.1 * i) + ",1200,80," + std::to_string(40.0 - 0.001 * i) + "\n";
    }
    text += last;
    const std::string stem = name.substr(0, name.find('.'));
    std::filesystem::copy_file(Path("log.channels.json"), Path(stem + ".channels.json"),
                               std::filesystem::copy_options::overwrite_existing);
    return dir_.Write(name, text);
  }

 private:
  testing::TempDir dir_;
  Json model_;
  Json scenario_;
};

struct Case {
  std::string name;
  std::function<std::vector<std::string>(const Inputs&)> args;
  int exit_code;
  std::string message;  // a part of the one line on stderr
};

std::vector<Case> Cases() {
  const std::string sample_log = SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const std::string strata = SourcePath("samples/strata/synthetic-test-bench.json");
  return {
      {"model check: x = 1e308",
       [](const Inputs& in) {
         return std::vector<std::string>{
             "model", "check", in.Model("x.json", "/rocks/sandy_shale/penetration_rate/x", 1e308)};
       },
       2, "rocks.sandy_shale.penetration_rate.x: expected a number from -1 to 5, got 1e+308"},
      {"simulate: K = 1e308",
       [](const Inputs& in) {
         return std::vector<std::string>{
             "simulate",
             "--model",
             in.Model("k.json", "/rocks/sandy_shale/penetration_rate/K", 1e308),
             "--scenario",
             in.Path("scenario.json"),
             "-o",
             in.Path("out.csv")};
       },
       2, "penetration_rate.K: expected a number from 1e-12 to 1e+06"},
      {"simulate: feed delay_s 1e9",
       [](const Inputs& in) {
         return std::vector<std::string>{"simulate", "--model",
                                         in.Model("d9.json", "/actuators/feed/delay_s", 1e9),
                                         "--scenario", in.Path("scenario.json")};
       },
       2, "actuators.feed.delay_s: expected a number from 0 to 10"},
      {"simulate: rotary delay_s 1e6",
       [](const Inputs& in) {
         return std::vector<std::string>{"simulate", "--model",
                                         in.Model("d6.json", "/actuators/rotary/delay_s", 1e6),
                                         "--scenario", in.Path("scenario.json")};
       },
       2, "actuators.rotary.delay_s: expected a number from 0 to 10"},
      {"simulate: stop.time_s 1e12",
       [](const Inputs& in) {
         return std::vector<std::string>{"simulate",
                                         "--model",
                                         in.Path("model.json"),
                                         "--scenario",
                                         in.Scenario("t.json", "/stop/time_s", 1e12),
                                         "-o",
                                         in.Path("out.csv")};
       },
       2, "stop.time_s: expected a number in (0, 100000]"},
      {"simulate: plant step 1e-9 s",
       [](const Inputs& in) {
         return std::vector<std::string>{"simulate", "--model", in.Path("model.json"), "--scenario",
                                         in.Scenario("s.json", "/plant/step_s", 1e-9)};
       },
       2, "plant.step_s: expected a number from 1e-06 to 1"},
      {"model check: a rock given twice",
       [](const Inputs& in) {
         std::string text = testing::ReadText(in.Path("model.json"));
         const auto rocks = text.find("\"rocks\": {") + 10;
         text.insert(rocks, "\"sandy_shale\": {},");
         return std::vector<std::string>{"model", "check", in.dir().Write("dup.json", text)};
       },
       2, "rocks: expected each key once, got \"sandy_shale\" as member 1 and member"},
      {"inspect: a time cell of 1e308",
       [](const Inputs& in) {
         return std::vector<std::string>{"inspect", in.Log("huge.csv", 50, "1e308,1200,80,39\n")};
       },
       2, "huge.csv: line 52, column 1: expected rows at most 3600 s apart"},
      {"derive: the last time 1e7 s",
       [](const Inputs& in) {
         return std::vector<std::string>{"derive", in.Log("late.csv", 50, "1e7,1200,80,39\n"), "-o",
                                         in.Path("series.csv")};
       },
       2, "late.csv: line 52, column 1: expected rows at most 3600 s apart"},
      {"synth: a protocol rate that does not divide 1 kHz",
       [](const Inputs& in) {
         Json protocol = ReadJson(SourcePath("samples/protocols/actuator-steps.json"));
         protocol["sample_rate_hz"] = 300;
         return in.Synth("p300.json", protocol);
       },
       2, "sample_rate_hz: expected a rate that divides the plant's 1000 Hz step"},
      {"synth: a protocol rock the strata lack",
       [](const Inputs& in) {
         Json protocol = ReadJson(SourcePath("samples/protocols/feed-steps-sandy-shale.json"));
         for (auto& test : protocol["tests"]) test["rock"] = "granite";
         return in.Synth("pg.json", protocol);
       },
       2, "granite"},
      {"spectrum: --segment-s 1e9",
       [sample_log](const Inputs& in) {
         return std::vector<std::string>{"spectrum", sample_log, "--segment-s",
                                         "1e9",      "-o",       in.Path("psd.csv")};
       },
       2, "--segment-s: 1000000000.000000: expected a segment of at most the recording's length"},
      {"validate: --output-dir inside a file",
       [sample_log, strata](const Inputs& in) {
         return std::vector<std::string>{
             "validate", "--model", in.Path("model.json"), sample_log,
             "--strata", strata,    "--output-dir",        in.Path("model.json") + "/out"};
       },
       2, "model.json/out: Not a directory"},
      {"fit: a 200 MB single-line observation table",
       [](const Inputs& in) {
         return std::vector<std::string>{"fit", "--observations",
                                         in.Huge("long.csv", "", 'x', 200, "")};
       },
       2, "long.csv: line 1: expected a line of at most 1048576 bytes"},
      {"inspect: a 200 MB single-line log",
       [](const Inputs& in) {
         std::filesystem::copy_file(in.Path("log.channels.json"), in.Path("wide.channels.json"));
         return std::vector<std::string>{"inspect", in.Huge("wide.csv", "", ',', 200, "")};
       },
       2, "wide.csv: line 1: expected a line of at most 1048576 bytes"},
      {"inspect: a 600 MiB LAS file (sparse)",
       [](const Inputs& in) {
         const std::string path = in.Path("huge.las");
         { std::ofstream(path) << "~V\n"; }
         std::filesystem::resize_file(path, std::uintmax_t{600} << 20);
         return std::vector<std::string>{"inspect", path};
       },
       2, "huge.las: expected a file of at most 512 MiB (drillkit's limit for a file read whole)"},
      {"inspect: a 600 MiB DIGGS file (sparse)",
       [](const Inputs& in) {
         const std::string path = in.Path("huge.xml");
         { std::ofstream(path) << "<Diggs>"; }
         std::filesystem::resize_file(path, std::uintmax_t{600} << 20);
         return std::vector<std::string>{"inspect", path};
       },
       2, "huge.xml: expected a file of at most 512 MiB"},
      {"model check: a 100 MB JSON document",
       [](const Inputs& in) {
         return std::vector<std::string>{"model", "check",
                                         in.Huge("big.json", "{\"pad\": \"", 'y', 100, "\"}")};
       },
       2, "big.json: expected a JSON document of at most 16777216 bytes"},
      {"model check: no such file",
       [](const Inputs& in) {
         return std::vector<std::string>{"model", "check", in.Path("absent.json")};
       },
       2, "absent.json: no such file"},
      {"strata check: a layer 1e308 ft deep",
       [](const Inputs& in) {
         Json strata = ReadJson(SourcePath("samples/strata/chapter8-five-layers.json"));
         strata["layers"].back()["bottom_ft"] = 1e308;
         return std::vector<std::string>{"strata", "check", in.Write("deep.json", strata)};
       },
       2, "bottom_ft: expected a number from -100000 to 100000, got 1e+308"},
      {"filter-info: a FIR of order 1e8",
       [](const Inputs&) {
         return std::vector<std::string>{"filter-info", "--kind",    "fir",
                                         "--order",     "100000000", "--cutoff-hz",
                                         "1",           "--rate-hz", "10"};
       },
       2, "the FIR order must be from 1 to 65536"},
      {"margins: a speed of 1e9 rev/min",
       [](const Inputs& in) {
         return std::vector<std::string>{
             "margins", "--model", in.Path("model.json"), "--scenario", in.Path("scenario.json"),
             "--rpm",   "1e9"};
       },
       2, "--rpm"},
      {"observe: a strata file holding a key twice",
       [sample_log](const Inputs& in) {
         return std::vector<std::string>{
             "observe",
             sample_log,
             "--strata",
             in.dir().Write("twice.json",
                            R"({"schema": "drillkit.strata/1", "layers": [{"top_ft": 0,
                                "bottom_ft": 9, "rock": "a", "rock": "b"}]})"),
             "-o",
             in.Path("o.csv")};
       },
       2, "layers[0]: expected each key once, got \"rock\" as member 3 and member 4"},
      {"merge: a table naming a column twice",
       [](const Inputs& in) {
         return std::vector<std::string>{"merge", in.dir().Write("t.csv", "log,rock,rock\na,b,c\n"),
                                         "-o", in.Path("m.csv")};
       },
       2, "t.csv: line 1: expected each column once, got \"rock\" as column 2 and column 3"},
      {"report: an observation table with an unclosed quote",
       [](const Inputs& in) {
         return std::vector<std::string>{"report",
                                         "--model",
                                         in.Path("model.json"),
                                         "--observations",
                                         in.dir().Write("q.csv", "log,state\n\"open,1\n"),
                                         "-o",
                                         in.Path("r.html")};
       },
       2, "q.csv: line 2: expected a closing quote"},
      {"tune: a scenario that is not there",
       [](const Inputs& in) {
         return std::vector<std::string>{"tune", "--model", in.Path("model.json"), "--scenarios",
                                         in.Path("none.json")};
       },
       2, "none.json: no such file"},
      {"a misspelt subcommand",
       [](const Inputs&) {
         return std::vector<std::string>{"simulat", "--model", "m.json"};
       },
       2, "simulat: no such subcommand; did you mean \"simulate\"? (subcommands: model,"},
      {"inspect: a recording that does not exist",
       [](const Inputs& in) {
         return std::vector<std::string>{"inspect", in.Path("gone.flac")};
       },
       2, "gone.flac: no such file"},
      {"derive: a head position flat from end to end (rows written before the check)",
       [](const Inputs& in) {
         in.dir().Write("dead.channels.json", R"({"schema": "drillkit.channels/1",
           "csv": {"index_column": "time_s"},
           "channels": [{"column": "W", "quantity": "feed_pressure", "unit": "psi"},
                        {"column": "N", "quantity": "rotary_speed", "unit": "rpm"},
                        {"column": "P", "quantity": "rotation_pressure", "unit": "psi"},
                        {"column": "head", "quantity": "head_position", "unit": "ft"}]})");
         // 200 s at 10 Hz: the head never moves, flat past its 120 s window.
         std::string text = "time_s,W,N,P,head\n";
         for (int i = 0; i < 2000; ++i) text += std::to_string(0.1 * i) + ",1200,80,900,40\n";
         return std::vector<std::string>{"derive", in.dir().Write("dead.csv", text), "-o",
                                         in.Path("series.csv")};
       },
       2,
       "dead.csv: head_position: expected a head_position that gives a hole depth; it is invalid "
       "over the whole log"},
      {"derive: a recording without a map beside it",
       [](const Inputs& in) {
         return std::vector<std::string>{"derive", in.dir().Write("bare.csv", "time_s,W\n0,1\n"),
                                         "-o", in.Path("o.csv")};
       },
       2, "bare.csv: expected a channel map: pass --channels MAP or put"},
      {"fit: a foreign table without --columns",
       [](const Inputs& in) {
         return std::vector<std::string>{"fit", "--observations",
                                         in.dir().Write("own.csv", "name,WOB\nA,1\n")};
       },
       2,
       "own.csv: header: expected a column named \"log\" (a table of your own? map its columns "
       "with --columns"},
      {"inspect: a map naming a column nearly as the header does",
       [](const Inputs& in) {
         in.dir().Write("near.channels.json",
                        R"({"schema": "drillkit.channels/1", "csv": {"index_column": "time_s"},
                            "channels": [{"column": "Weight on bit kkgf",
                                          "quantity": "weight_on_bit", "unit": "klbf"}]})");
         return std::vector<std::string>{
             "inspect", in.dir().Write("near.csv", "time_s,Weight on Bit\n0,1\n0.1,1\n")};
       },
       2,
       "expected a column \"Weight on bit kkgf\" in the header; did you mean \"Weight on Bit\"?"},
      {"batch: an empty run",
       [](const Inputs& in) {
         return std::vector<std::string>{
             "batch", in.Write("empty.json", {{"schema", "drillkit.batch/1"},
                                              {"output_dir", in.Path("fleet")},
                                              {"run", Json::array()},
                                              {"strata", "s.json"},
                                              {"holes", {{{"log", "a.flac"}}}}})};
       },
       2, "run: expected at least one step"},
      {"batch: a malformed shard",
       [](const Inputs& in) {
         return std::vector<std::string>{"batch",
                                         in.Write("one.json", {{"schema", "drillkit.batch/1"},
                                                               {"output_dir", in.Path("fleet")},
                                                               {"run", {"observe"}},
                                                               {"strata", "s.json"},
                                                               {"holes", {{{"log", "a.flac"}}}}}),
                                         "--shard", "0/1/2"};
       },
       2, "--shard: 0/1/2: expected I/N, two whole numbers"},
  };
}

TEST(Reliability, AbsurdInputIsOneLineExitTwoWithNothingLeftBehind) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const Inputs inputs;
    const std::vector<std::string> args = c.args(inputs);
    const std::vector<std::string> before = inputs.dir().Entries();
    const testing::MeasuredRun run = testing::RunDrillkitMeasured(args, 120.0);
    std::cout << "  " << c.name << ": exit " << run.result.exit_code << ", " << run.seconds
              << " s, " << run.peak_kb / 1024 << " MB\n";
    ASSERT_FALSE(run.killed) << "still running after 120 s";
    EXPECT_EQ(run.result.exit_code, c.exit_code) << run.result.err;
    EXPECT_EQ(testing::LineCount(run.result.err), 1) << run.result.err;
    EXPECT_THAT(run.result.err, HasSubstr(c.message));
    EXPECT_EQ(inputs.dir().Entries(), before);
    if (!testing::Sanitized()) {
      EXPECT_LT(run.peak_kb, 200 * 1024);
    }
  }
}

// A value below the smallest normal double is a number, as the C library reads it: a
// validation series holding one is drawn, not refused.
TEST(Reliability, DenormalValueInAValidationSeriesIsDrawn) {
  const testing::TempDir dir;
  std::string csv =
      "time_s,depth_ft,rock,recorded_feed_psi,simulated_feed_psi,recorded_rot_psi,"
      "simulated_rot_psi,recorded_rpm,simulated_rpm,recorded_rate_ft_per_hr,"
      "simulated_rate_ft_per_hr\n";
  for (int i = 0; i < 20; ++i) {
    csv += std::to_string(0.1 * i) + ",40,sandy_shale,1200,1.5e-310,900,901,80,80,50,49\n";
  }
  const std::string series = dir.Write("log.validation.csv", csv);
  const auto run =
      testing::RunDrillkit({"report", "--model", SourcePath("samples/models/delta-mine-1990.json"),
                            "--validation", series, "-o", (dir.path() / "r.html").string()});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(testing::ReadText(dir.path() / "r.html"), HasSubstr("log.validation.csv"));
}

// Rock names holding the CSV's own delimiter, a quote and a newline survive observe, merge
// and fit: every table is written and read per RFC 4180.
TEST(Reliability, RockNamesWithCommaQuoteAndNewlineRoundTrip) {
  const testing::TempDir dir;
  Json strata = ReadJson(SourcePath("samples/strata/synthetic-test-bench.json"));
  const std::string awkward = "shale, \"grey\"\nlower";
  strata["layers"][1]["rock"] = awkward;
  const std::string strata_path = dir.Write("strata.json", strata.dump());
  const std::string table = (dir.path() / "obs.csv").string();
  auto run = testing::RunDrillkit({"observe", SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                                   "--strata", strata_path, "--model",
                                   SourcePath("samples/models/delta-mine-1990.json"), "-o", table});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string merged = (dir.path() / "merged.csv").string();
  run = testing::RunDrillkit({"merge", table, table, "-o", merged});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = testing::RunDrillkit({"fit", "--observations", merged});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("shale, \"grey\""));
  EXPECT_THAT(testing::ReadText(merged), HasSubstr("\"shale, \"\"grey\"\"\nlower\""));
}

// A disk that fills part way: the run's CSV fits and its plot does not, or neither fits. The
// command exits 2 naming the file, and the folder holds neither output nor temporary. Needs
// root to mount the small tmpfs; skipped otherwise.
TEST(Reliability, FullDiskLeavesNeitherOutput) {
  const testing::TempDir dir;
  const std::vector<std::string> run = {"simulate", "--model",
                                        SourcePath("samples/models/delta-mine-1990.json"),
                                        "--scenario", SourcePath("samples/scenarios/fig8-3.json")};
  auto whole = run;
  whole.insert(whole.end(), {"-o", (dir.path() / "run.csv").string(), "--plot",
                             (dir.path() / "run.svg").string()});
  ASSERT_EQ(testing::RunDrillkit(whole).exit_code, 0);
  const auto csv_bytes = std::filesystem::file_size(dir.path() / "run.csv");
  const auto svg_bytes = std::filesystem::file_size(dir.path() / "run.svg");
  const std::filesystem::path disk = dir.path() / "disk";
  std::filesystem::create_directories(disk);
  for (const std::uintmax_t size : {csv_bytes + svg_bytes / 2, csv_bytes / 2}) {
    SCOPED_TRACE("a disk of " + std::to_string(size) + " bytes");
    const std::string mount = "mount -t tmpfs -o size=" + std::to_string(size) + " tmpfs '" +
                              disk.string() + "' 2>/dev/null";
    if (std::system(mount.c_str()) != 0) GTEST_SKIP() << "cannot mount a tmpfs (not root)";
    auto full = run;
    full.insert(full.end(),
                {"-o", (disk / "run.csv").string(), "--plot", (disk / "run.svg").string()});
    const auto result = testing::RunDrillkit(full);
    const std::vector<std::string> left = [&] {
      std::vector<std::string> names;
      for (const auto& entry : std::filesystem::directory_iterator(disk)) {
        names.push_back(entry.path().filename().string());
      }
      return names;
    }();
    std::system(("umount '" + disk.string() + "'").c_str());
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_EQ(testing::LineCount(result.err), 1) << result.err;
    EXPECT_THAT(result.err, HasSubstr("is the disk full?"));
    EXPECT_THAT(left, ::testing::IsEmpty());
  }
}

}  // namespace
}  // namespace drillkit::cli
