// batch --store as a fleet runs it: 1000 holes, the batch killed part way (SIGKILL), resumed
// and stopped again (SIGINT), then resumed to the end. The store, queried with the sqlite3
// shell, holds each hole once with exactly the observations of its folder's table; two shards
// writing one store at once keep every hole; a file that is not a store is refused before any
// hole runs.
#include "store/fleet_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "regression/observation_table.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::RunProgram;
using testing::SourcePath;
namespace fs = std::filesystem;

std::string Query(const std::string& store, const std::string& sql) {
  const auto run = RunProgram("sqlite3", {"-batch", store, sql});
  EXPECT_EQ(run.exit_code, 0) << sql << "\n" << run.err;
  return run.out;
}

// `holes` production holes: up to 25 synthetic logs (seeds 1-25) of two layers, each the log
// of every 25th hole (a hard link, so each hole is its own file and folder), four rigs and a new
// bit every 50 holes.
class Fleet {
 public:
  explicit Fleet(int holes) : holes_(holes) {
    dir_.Write("strata.json", R"({"schema": "drillkit.strata/1", "layers": [)"
                              R"({"top_ft": 0, "bottom_ft": 4, "rock": "lawson_shale"},)"
                              R"({"top_ft": 4, "bottom_ft": 9, "rock": "anvil_rock_sandstone"}]})");
    dir_.Write("drill.json",
               R"({"schema": "drillkit.protocol/1", "sample_rate_hz": 100, "start_depth_ft": 1,)"
               R"( "drilling": {"feed_psi": 1200, "rpm": 80}, "tests": [], "end_depth_ft": 6})");
    fs::create_directories(dir_.path() / "logs");
    const int seeds = std::min(25, holes);
    for (int s = 1; s <= seeds; ++s) {
      const auto synth =
          RunDrillkit({"synth", "--model", SourcePath("samples/models/delta-mine-1990.json"),
                       "--strata", Path("strata.json"), "--protocol", Path("drill.json"), "--seed",
                       std::to_string(s), "-o", Path("seed-" + std::to_string(s) + ".flac")});
      EXPECT_EQ(synth.exit_code, 0) << synth.err;
    }
    nlohmann::json list = nlohmann::json::array();
    for (int h = 0; h < holes; ++h) {
      const std::string log = "logs/hole-" + std::to_string(h) + ".flac";
      fs::create_hard_link(Path("seed-" + std::to_string(h % seeds + 1) + ".flac"), Path(log));
      list.push_back({{"log", log},
                      {"rig", "rig-" + std::to_string(h % 4)},
                      {"bit", "bit-" + std::to_string(h / 50)}});
    }
    dir_.Write("fleet.json", nlohmann::json({{"schema", "drillkit.batch/1"},
                                             {"output_dir", "out"},
                                             {"run", {"observe"}},
                                             {"observe_by", "depth"},
                                             {"strata", "strata.json"},
                                             {"channels", "seed-1.channels.json"},
                                             {"holes", list}})
                                 .dump());
  }
  std::string Path(const std::string& name) const { return (dir_.path() / name).string(); }
  int holes() const { return holes_; }

 private:
  testing::TempDir dir_;
  int holes_;
};

// Starts the batch and stops it with `signal` once it has reported `reported` holes; returns
// how many it had reported then.
int StopBatchPartWay(const Fleet& fleet, const std::string& store, int reported, int signal) {
  const std::string out = fleet.Path("run.out");
  const pid_t pid = testing::StartDrillkit(
      {"batch", fleet.Path("fleet.json"), "--jobs", "2", "--store", store}, out);
  int lines = 0;
  for (int waited_ms = 0; waited_ms < 600000; waited_ms += 5) {
    lines = testing::LineCount(testing::ReadText(out));
    if (lines >= reported) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal) << "status " << status;
  return lines;
}

TEST(FleetStore, BatchOf1000HolesStoppedTwiceAndResumedHoldsEachHoleOnce) {
  // The sanitized build runs the same code paths on a tenth of the fleet.
  const Fleet fleet(testing::Sanitized() ? 100 : 1000);
  const int n = fleet.holes();
  const std::string store = fleet.Path("fleet.sqlite");

  const int first = StopBatchPartWay(fleet, store, n / 4, SIGKILL);
  // Each hole is written to the store before its lines are printed, so the store holds at
  // least the holes reported, and, stopped part way, not all of them.
  const int kept = std::stoi(Query(store, "SELECT COUNT(*) FROM holes"));
  EXPECT_GE(kept, first);
  EXPECT_LT(kept, n);
  StopBatchPartWay(fleet, store, n / 2, SIGINT);
  const auto rest = RunDrillkit({"batch", fleet.Path("fleet.json"), "--store", store});
  ASSERT_EQ(rest.exit_code, 0) << rest.err;

  const std::string N = std::to_string(n);
  EXPECT_EQ(Query(store,
                  "SELECT COUNT(*), COUNT(DISTINCT hole), SUM(status = 'ok'), "
                  "MIN(drilling_order), MAX(drilling_order), COUNT(DISTINCT drilling_order) "
                  "FROM holes"),
            N + "|" + N + "|" + N + "|0|" + std::to_string(n - 1) + "|" + N + "\n");
  EXPECT_EQ(Query(store, "SELECT COUNT(*), COUNT(DISTINCT hole) FROM steps"), N + "|" + N + "\n");
  // Every hole's observations, counted per hole, are its folder's table's rows.
  std::istringstream counts(
      Query(store, "SELECT hole, COUNT(*) FROM observations GROUP BY hole ORDER BY hole"));
  int holes_with_rows = 0;
  for (std::string line; std::getline(counts, line); ++holes_with_rows) {
    const std::string hole = line.substr(0, line.find('|'));
    const auto table =
        regression::ReadObservationsCsv(fleet.Path("out/" + hole + "/observations.csv"));
    EXPECT_EQ(std::stoul(line.substr(line.find('|') + 1)), table.rows.size()) << hole;
    EXPECT_GE(table.rows.size(), 4u) << hole;
  }
  EXPECT_EQ(holes_with_rows, n) << Query(
      store,
      "SELECT h.hole, h.w_quantity, s.status, s.reason, s.exit_code FROM holes h JOIN steps s "
      "USING (hole) WHERE NOT EXISTS (SELECT 1 FROM observations o WHERE o.hole = h.hole)");
  // And to the last bit, for a hole of each seed.
  const store::FleetStore opened(store);
  for (int h = 0; h < 25; ++h) {
    const std::string hole = "hole-" + std::to_string(h);
    const auto want =
        regression::ReadObservationsCsv(fleet.Path("out/" + hole + "/observations.csv"));
    const auto got = opened.Observations(hole);
    ASSERT_TRUE(got.has_value()) << hole;
    ASSERT_EQ(got->rows.size(), want.rows.size());
    for (std::size_t r = 0; r < want.rows.size(); ++r) {
      for (const auto& c : regression::NumberColumns(want.quantities)) {
        const double a = c.get(got->rows[r]), b = c.get(want.rows[r]);
        EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << hole << " " << c.name;
      }
    }
  }
}

TEST(FleetStore, TwoShardsWritingOneStoreAtOnceKeepEveryHole) {
  const Fleet fleet(60);
  const std::string store = fleet.Path("fleet.sqlite");
  std::vector<pid_t> shards;
  for (const std::string shard : {"0", "1"}) {
    shards.push_back(testing::StartDrillkit({"batch", fleet.Path("fleet.json"), "--jobs", "1",
                                             "--shard", shard + "/2", "--store", store},
                                            "", fleet.Path("shard-" + shard + ".err")));
  }
  for (std::size_t s = 0; s < shards.size(); ++s) {
    int status = 0;
    waitpid(shards[s], &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "status " << status << ": "
        << testing::ReadText(fleet.Path("shard-" + std::to_string(s) + ".err"));
  }
  EXPECT_EQ(Query(store, "SELECT COUNT(DISTINCT hole), SUM(drilling_order) FROM holes"),
            "60|1770\n");
}

TEST(FleetStore, AFileThatIsNotAStoreIsRefusedBeforeAnyHoleRuns) {
  const Fleet fleet(2);
  const testing::TempDir dir;
  const std::string notes = dir.Write("notes.sqlite", "hole 1: anvil rock\n");
  const auto batch = RunDrillkit({"batch", fleet.Path("fleet.json"), "--store", notes});
  EXPECT_EQ(batch.exit_code, 2);
  EXPECT_EQ(batch.err,
            "drillkit: " + notes + ": expected an SQLite database (a drillkit fleet store)\n");
  EXPECT_FALSE(fs::exists(fleet.Path("out")));
  EXPECT_EQ(testing::ReadText(notes), "hole 1: anvil rock\n");

  const std::string model = SourcePath("samples/models/delta-mine-1990.json");
  const std::string absent = (dir.path() / "absent.sqlite").string();
  const auto missing = RunDrillkit({"track", "--store", absent, "--model", model, "-o", "t.json"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr(absent + ": expected a fleet store that batch --store"));
  EXPECT_FALSE(fs::exists(absent));
  const auto both = RunDrillkit(
      {"track", fleet.Path("fleet.json"), "--store", absent, "--model", model, "-o", "t.json"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("expected a batch manifest or --store, one of the two"));
  EXPECT_EQ(testing::LineCount(both.err), 1);
}

}  // namespace
}  // namespace drillkit::cli
