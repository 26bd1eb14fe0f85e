// Simulations per second of a `drillkit tune` run: the whole search (the 48-point grid and
// 40 Nelder-Mead evaluations) of the scheduled controller over samples/scenarios/robust (78
// scenarios), on one thread and on two, best of `repeats`. Usage: tune_bench [SOURCE_DIR
// [REPEATS]].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "control/tune.h"
#include "model/model_file.h"
#include "sim/scenario_file.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Run {
  double wall_s = 1e300;
  long simulations = 0;
  double simulated_s = 0.0;
  drillkit::control::Gains best;
  double cost = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : DRILLKIT_SOURCE_DIR;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  const auto model = drillkit::model::ReadModelFile(root + "/samples/models/delta-mine-1990.json");
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(root + "/samples/scenarios/robust")) {
    files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<drillkit::sim::Scenario> scenarios;
  for (const auto& file : files) {
    scenarios.push_back(drillkit::sim::ReadScenarioForModel(file, model));
  }

  std::printf("tune_bench: %zu scenarios, scheduled controller, grid 4x4x3 + 40 refinements\n",
              scenarios.size());
  std::printf("%-8s %10s %12s %14s %18s %s\n", "threads", "wall (s)", "simulations",
              "simulations/s", "plant s per wall s", "best gains (kp, ki, kv), cost");
  std::vector<Run> runs;
  for (const int threads : {1, 2}) {
    Run run;
    for (int r = 0; r < repeats; ++r) {
      drillkit::control::TuneSettings settings;
      settings.threads = threads;
      double simulated_s = 0.0;
      const auto start = Clock::now();
      const auto result =
          drillkit::control::Tune(model, drillkit::control::CasesOnTheModel(model, scenarios),
                                  settings, [&](const drillkit::control::Evaluation& e, int) {
                                    for (const auto& c : e.cases) simulated_s += c.simulated_s;
                                  });
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      if (wall < run.wall_s) {
        run.wall_s = wall;
        run.simulations = result.simulations;
        run.best = result.best.gains;
        run.cost = result.best.cost;
        run.simulated_s = simulated_s;
      }
    }
    std::printf("%-8d %10.2f %12ld %14.0f %18.3g %.1f, %.1f, %.1f, %.4f\n", threads, run.wall_s,
                run.simulations, static_cast<double>(run.simulations) / run.wall_s,
                run.simulated_s / run.wall_s, run.best.kp, run.best.ki, run.best.kv, run.cost);
    runs.push_back(run);
  }
  std::printf("two threads against one: %.2fx; same result: %s\n", runs[0].wall_s / runs[1].wall_s,
              runs[0].cost == runs[1].cost ? "yes" : "NO");
  return runs[0].cost == runs[1].cost ? 0 : 1;
}
