#include <string>
#include <vector>

#include "cli/run.h"
#include "cli/step_worker.h"
#include "core/cleanup.h"

int main(int argc, char** argv) {
  drillkit::InstallCleanupHandlers();
  if (argc == 2 && argv[1] == std::string(drillkit::cli::kStepWorkerArgument)) {
    return drillkit::cli::ServeSteps(drillkit::cli::kStepRequestFd, drillkit::cli::kStepReplyFd);
  }
  return drillkit::cli::RunDrillkit(std::vector<std::string>(argv, argv + argc));
}
