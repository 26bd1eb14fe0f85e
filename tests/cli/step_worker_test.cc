// batch's resident step workers: one worker serves step after step, its output and errors in
// each step's log; a step that kills its worker is told failed with 128 + the signal, and the
// next step gets a fresh worker.
#include "cli/step_worker.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;

TEST(StepWorker, RunsDrillkitStepsInOneWorkerEachIntoItsLog) {
  const testing::TempDir dir;
  StepWorker worker(DRILLKIT_BINARY);
  const std::string first = (dir.path() / "first.log").string();
  const std::string second = (dir.path() / "second.log").string();
  EXPECT_EQ(
      worker.Run({"model", "check", SourcePath("samples/models/delta-mine-1990.json")}, first), 0);
  // The same worker, a bad input: exit 2 and the one-line error, in this step's log only.
  EXPECT_EQ(worker.Run({"model", "check", (dir.path() / "none.json").string()}, second), 2);
  const auto direct =
      testing::RunDrillkit({"model", "check", SourcePath("samples/models/delta-mine-1990.json")});
  EXPECT_EQ(testing::ReadText(first), direct.out + direct.err);
  EXPECT_EQ(testing::LineCount(testing::ReadText(second)), 1);
  EXPECT_THAT(testing::ReadText(second), HasSubstr("none.json"));
}

// A stand-in worker that speaks the protocol, notes each start, and kills itself with
// SIGSEGV on a request naming "crash".
std::string FakeWorker(const testing::TempDir& dir) {
  const std::string starts = (dir.path() / "starts").string();
  const std::string path = dir.Write("worker.sh", "#!/bin/bash\necho $$ >> " + starts + R"(
while IFS= read -r line <&3; do
  case $line in
    *crash*) kill -SEGV $$ ;;
    *) echo 0 >&4 ;;
  esac
done
)");
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

TEST(StepWorker, ACrashEndsOnlyItsStepAndTheNextStepGetsAFreshWorker) {
  const testing::TempDir dir;
  StepWorker worker(FakeWorker(dir));
  const std::string log = (dir.path() / "step.log").string();
  EXPECT_EQ(worker.Run({"observe"}, log), 0);
  EXPECT_EQ(worker.Run({"fit"}, log), 0);
  EXPECT_EQ(worker.Run({"crash"}, log), 128 + SIGSEGV);
  EXPECT_EQ(worker.Run({"validate"}, log), 0);
  // One worker for the first three steps, a second after the crash.
  EXPECT_EQ(testing::LineCount(testing::ReadText((dir.path() / "starts").string())), 2);
}

TEST(StepWorker, NoWorkerIs127) {
  const testing::TempDir dir;
  StepWorker worker((dir.path() / "no-such-program").string());
  EXPECT_EQ(worker.Run({"observe"}, (dir.path() / "step.log").string()), 127);
}

}  // namespace
}  // namespace drillkit::cli
