// Stopped at random moments (seeded): SIGINT, which drillkit handles, and SIGKILL, which it
// cannot. A final file is never partial (it is absent, or byte for byte what an uninterrupted
// run writes), SIGINT leaves no temporary and no gnuplot behind, and the next complete run
// sweeps whatever a SIGKILL left.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using testing::SourcePath;
namespace fs = std::filesystem;

double TimeToFinish(const std::vector<std::string>& args) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  waitpid(testing::StartDrillkit(args), &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Every temporary (`.NAME.tmp.PID`, and the plot's scratch files) below `folder`, or only
// those of the process `pid` (its children included) when it is given.
std::vector<std::string> Temporaries(const fs::path& folder, pid_t pid = 0) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    const auto marker = name.rfind(".tmp.");
    if (marker == std::string::npos) continue;
    if (pid == 0 || std::stol(name.substr(marker + 5)) >= pid)
      found.push_back(entry.path().string());
  }
  return found;
}

// Whether any process still runs with `text` in its command line (a gnuplot drawing into
// the test's folder, a batch's child).
bool ProcessMentions(const std::string& text) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = testing::ReadText(entry.path() / "cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find(text) != std::string::npos && std::stoi(name) != getpid()) return true;
  }
  return false;
}

bool NoProcessMentions(const std::string& text) {
  for (int i = 0; i < 200 && ProcessMentions(text); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return !ProcessMentions(text);
}

// Runs `args` 20 times (after `before_each`), stopping each at a random moment within the
// uninterrupted run's time, SIGINT and SIGKILL in turn; `outputs` are checked against
// `reference` after each.
void StopAtRandomMoments(const std::vector<std::string>& args,
                         const fs::path& folder,
                         const std::vector<fs::path>& outputs,
                         const std::vector<std::string>& reference,
                         double run_s,
                         const std::function<void()>& before_each) {
  std::mt19937 random(20261216);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * run_s);
  int completed = 0;
  for (int i = 0; i < 20; ++i) {
    const int signal_number = i % 2 == 0 ? SIGINT : SIGKILL;
    SCOPED_TRACE("stop " + std::to_string(i) + (signal_number == SIGINT ? " SIGINT" : " SIGKILL"));
    before_each();
    const pid_t pid = testing::StartDrillkit(args);
    std::this_thread::sleep_for(std::chrono::duration<double>(moment(random)));
    kill(pid, signal_number);
    int status = 0;
    waitpid(pid, &status, 0);
    completed += WIFEXITED(status) && WEXITSTATUS(status) == 0;
    for (std::size_t k = 0; k < outputs.size(); ++k) {
      if (fs::exists(outputs[k])) {
        EXPECT_EQ(testing::ReadText(outputs[k]), reference[k]) << outputs[k] << " is partial";
      }
    }
    EXPECT_TRUE(NoProcessMentions(folder.string())) << "a child process outlived the stop";
    // A SIGKILL's temporaries stay until a later run sweeps them; a SIGINT's never do. (Pids
    // grow between the runs here: the run's children have pids above its own.)
    if (signal_number == SIGINT) {
      EXPECT_THAT(Temporaries(folder, pid), ::testing::IsEmpty());
    }
  }
  std::cout << "  " << completed << " of 20 runs had finished when stopped\n";
  ASSERT_EQ(TimeToFinish(args) > 0.0, true);
  EXPECT_THAT(Temporaries(folder), ::testing::IsEmpty());
  for (std::size_t k = 0; k < outputs.size(); ++k)
    EXPECT_EQ(testing::ReadText(outputs[k]), reference[k]);
}

TEST(Interruption, SimulateWithPlotIsNeverLeftPartial) {
  const testing::TempDir dir;
  const fs::path runs = dir.path() / "runs";
  fs::create_directories(runs);
  const std::vector<fs::path> outputs = {runs / "hole.csv", runs / "hole.svg"};
  const std::vector<std::string> args = {"simulate",
                                         "--model",
                                         SourcePath("samples/models/delta-mine-1990.json"),
                                         "--scenario",
                                         SourcePath("samples/scenarios/test-hole-140ft.json"),
                                         "-o",
                                         outputs[0].string(),
                                         "--plot",
                                         outputs[1].string()};
  const double run_s = TimeToFinish(args);
  const std::vector<std::string> reference = {testing::ReadText(outputs[0]),
                                              testing::ReadText(outputs[1])};
  ASSERT_FALSE(reference[0].empty());
  for (const fs::path& output : outputs) fs::remove(output);
  StopAtRandomMoments(args, runs, outputs, reference, run_s, [] {});
}

TEST(Interruption, BatchIsNeverLeftPartial) {
  const testing::TempDir dir;
  const fs::path fleet = dir.path() / "fleet";
  const std::string manifest = dir.Write(
      "manifest.json",
      nlohmann::json({{"schema", "drillkit.batch/1"},
                      {"output_dir", fleet.string()},
                      {"run", {"observe"}},
                      {"model", SourcePath("samples/models/delta-mine-1990.json")},
                      {"strata", SourcePath("samples/strata/synthetic-test-bench.json")},
                      {"holes",
                       {{{"log", SourcePath("samples/logs/feed-steps-five-rocks.flac")}},
                        {{"log", SourcePath("samples/logs/speed-steps-five-rocks.flac")}}}}})
          .dump());
  const std::vector<std::string> args = {"batch", manifest, "--jobs", "2"};
  const double run_s = TimeToFinish(args);
  const std::vector<fs::path> outputs = {fleet / "feed-steps-five-rocks" / "observations.csv",
                                         fleet / "speed-steps-five-rocks" / "observations.csv"};
  const std::vector<std::string> reference = {testing::ReadText(outputs[0]),
                                              testing::ReadText(outputs[1])};
  ASSERT_FALSE(reference[0].empty());
  fs::remove_all(fleet);
  // Without their records the steps run again each time, over the outputs of the last.
  const auto forget_records = [&] {
    if (!fs::exists(fleet)) return;
    for (const auto& entry : fs::recursive_directory_iterator(fleet)) {
      if (entry.path().string().ends_with(".record.json")) fs::remove(entry.path());
    }
  };
  StopAtRandomMoments(args, fleet.parent_path(), outputs, reference, run_s, forget_records);
}

}  // namespace
}  // namespace drillkit::cli
