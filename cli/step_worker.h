#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace drillkit::cli {

// batch's resident workers. A worker is a drillkit process started once per job slot
// (`drillkit __step-worker`, fed on descriptor 3 and answering on 4) that runs step after
// step in-process, each with its standard output and error in the step's log, instead of one
// process per step. A step that crashes its worker ends only that worker: the step is told
// failed with 128 + the signal, and the next step starts a fresh worker.
inline constexpr const char* kStepWorkerArgument = "__step-worker";
inline constexpr int kStepRequestFd = 3;
inline constexpr int kStepReplyFd = 4;

// The worker's side: for each request line {"args": [...], "log": PATH} on `requests`, runs
// drillkit with those arguments (RunDrillkit) writing its output and errors to PATH, and
// answers with its exit code on a line. Returns 0 when `requests` ends.
int ServeSteps(int requests, int replies);

// batch's side: one worker, started on first use and again after it dies.
class StepWorker {
 public:
  // `program` with kStepWorkerArgument is the worker ("/proc/self/exe" for drillkit itself).
  explicit StepWorker(std::string program);
  ~StepWorker();
  StepWorker(const StepWorker&) = delete;
  StepWorker& operator=(const StepWorker&) = delete;

  // Runs drillkit `args` (without the program's name) in the worker, its output and errors
  // to `log`: the step's exit code, 128 + the signal that ended the worker during the step,
  // or 127 when no worker could be started.
  int Run(const std::vector<std::string>& args, const std::string& log);

 private:
  bool Start();
  void Stop();

  std::string program_;
  pid_t pid_ = -1;
  int requests_ = -1;  // our end of the worker's descriptor 3
  int replies_ = -1;   // ... and of its 4
};

}  // namespace drillkit::cli
