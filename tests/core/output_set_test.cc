// Outputs that appear together or not at all; temporaries removed on a stop signal and swept
// after a kill.
#include "core/output_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "core/cleanup.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit {
namespace {

using ::testing::HasSubstr;

TEST(OutputSet, NothingAppearsBeforeCommitAndAllAppearAtIt) {
  const testing::TempDir dir;
  const std::string a = (dir.path() / "a.csv").string();
  const std::string b = (dir.path() / "b.svg").string();
  OutputSet outputs;
  outputs.Write(a, [](std::ostream& out) { out << "table\n"; });
  outputs.Write(b, [](std::ostream& out) { out << "<svg/>\n"; });
  EXPECT_FALSE(std::filesystem::exists(a));
  EXPECT_FALSE(std::filesystem::exists(b));
  outputs.Commit();
  EXPECT_EQ(testing::ReadText(a), "table\n");
  EXPECT_EQ(testing::ReadText(b), "<svg/>\n");
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"a.csv", "b.svg"}));
}

TEST(OutputSet, AFailingSecondOutputLeavesTheFirstAsItWas) {
  const testing::TempDir dir;
  const std::string a = dir.Write("a.csv", "old\n");
  try {
    OutputSet outputs;
    outputs.Write(a, [](std::ostream& out) { out << "new\n"; });
    outputs.Write((dir.path() / "b.svg").string(),
                  [](std::ostream&) { throw std::runtime_error("plot failed"); });
    outputs.Commit();
    FAIL() << "expected the plot's failure";
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(testing::ReadText(a), "old\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"a.csv"});
}

TEST(OutputSet, AFolderThatIsAFileIsOneLineError) {
  const testing::TempDir dir;
  const std::string file = dir.Write("plain", "x");
  OutputSet outputs;
  try {
    outputs.Write(file + "/out.csv", [](std::ostream& out) { out << "x"; });
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("expected an existing folder"));
  }
}

TEST(OutputSet, ReservedTemporaryMustBeWritten) {
  const testing::TempDir dir;
  OutputSet outputs;
  outputs.Reserve((dir.path() / "plot.svg").string());
  EXPECT_THROW(outputs.Commit(), InputError);
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(Cleanup, StaleTemporariesOfDeadProcessesAreSwept) {
  const testing::TempDir dir;
  // A process that has ended: its pid is free once it is reaped.
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = ".out.csv.tmp." + std::to_string(dead);
  const std::string live = ".out.csv.tmp." + std::to_string(getppid());
  dir.Write(stale, "half");
  dir.Write(live, "being written");
  dir.Write("keep.csv", "x");
  SweepStaleTemporaries(dir.path());
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{live, "keep.csv"}));
}

TEST(Cleanup, StopSignalRemovesRegisteredTemporariesAndEndsByTheSignal) {
  const testing::TempDir dir;
  const std::string target = (dir.path() / "run.csv").string();
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    InstallCleanupHandlers();
    OutputSet outputs;
    outputs.Write(target, [](std::ostream& out) { out << "half written"; });
    const char done = 1;
    if (write(ready[1], &done, 1) != 1) _exit(3);
    pause();
    _exit(4);
  }
  char done = 0;
  ASSERT_EQ(read(ready[0], &done, 1), 1);
  EXPECT_EQ(dir.Entries().size(), 1u);  // the temporary, before the signal
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(dir.Entries().empty());
  close(ready[0]);
  close(ready[1]);
}

TEST(Cleanup, ChildProcessReportsItsExitCode) {
  EXPECT_EQ(RunChildProcess({"sh", "-c", "exit 7"}, "", "", ""), 7);
  EXPECT_EQ(RunChildProcess({"no-such-program-drillkit"}, "", "", ""), 127);
  const testing::TempDir dir;
  const std::string log = (dir.path() / "log").string();
  EXPECT_EQ(RunChildProcess({"sh", "-c", "echo out; echo err >&2"}, "", log, log), 0);
  EXPECT_EQ(testing::ReadText(log), "out\nerr\n");
}

// The stop signal's handler reaps the children it ends; a thread that then waits for one (a
// batch step's) must not take the status it never got for a success.
TEST(Cleanup, AChildReapedByTheStopHandlerIsNeverASuccess) {
  const pid_t child = StartChildProcess({"sh", "-c", "exit 0"}, "", "", "", {});
  ASSERT_GT(child, 0);
  int status = -1;
  ASSERT_EQ(waitpid(child, &status, 0), child);  // as OnStopSignal does
  EXPECT_EQ(status, 0);
  EXPECT_EQ(WaitChildProcess(child), 128 + SIGTERM);
}

}  // namespace
}  // namespace drillkit
