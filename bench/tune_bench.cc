// Simulations per second of a `drillkit tune` run: the whole search (the 48-point grid and
// 40 Nelder-Mead evaluations) of the scheduled controller over samples/scenarios/robust (78
// scenarios), and the same search as `tune --ensemble PLANTS --perturb rpm=20:130` over
// figure 8.3's column (PLANTS drawn around the model, seed 1, then reported on 200 others),
// each on one thread and on two, best of `repeats`. Usage: tune_bench [SOURCE_DIR [REPEATS
// [PLANTS]]].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "control/ensemble.h"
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

// The search over `cases` on one thread and on two; false when the two disagree.
bool TimeSearch(const drillkit::model::DrillModel& model,
                const std::vector<drillkit::control::TuneCase>& cases,
                int repeats,
                std::vector<Run>& runs) {
  std::printf("%-8s %10s %12s %14s %18s %s\n", "threads", "wall (s)", "simulations",
              "simulations/s", "plant s per wall s", "best gains (kp, ki, kv), cost");
  for (const int threads : {1, 2}) {
    Run run;
    for (int r = 0; r < repeats; ++r) {
      drillkit::control::TuneSettings settings;
      settings.threads = threads;
      double simulated_s = 0.0;
      const auto start = Clock::now();
      const auto result = drillkit::control::Tune(model, cases, settings,
                                                  [&](const drillkit::control::Evaluation& e, int) {
                                                    for (const auto& c : e.cases)
                                                      simulated_s += c.simulated_s;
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
  const Run& one = runs[runs.size() - 2];
  const Run& two = runs.back();
  std::printf("two threads against one: %.2fx; same result: %s\n", one.wall_s / two.wall_s,
              one.cost == two.cost ? "yes" : "NO");
  return one.cost == two.cost;
}

int Meeting(const drillkit::control::Evaluation& e) {
  int meeting = 0;
  for (const auto& c : e.cases) meeting += c.meets_targets ? 1 : 0;
  return meeting;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : DRILLKIT_SOURCE_DIR;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  const int plants = argc > 3 ? std::max(1, std::atoi(argv[3])) : 40;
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
  std::vector<Run> runs;
  std::printf("tune_bench: %zu scenarios, scheduled controller, grid 4x4x3 + 40 refinements\n",
              scenarios.size());
  bool same =
      TimeSearch(model, drillkit::control::CasesOnTheModel(model, scenarios), repeats, runs);

  drillkit::control::PerturbRanges ranges;
  ranges.rpm = drillkit::control::Range{20.0, 130.0};
  const std::vector<drillkit::sim::Scenario> column = {
      drillkit::sim::ReadScenarioForModel(root + "/samples/scenarios/fig8-3.json", model)};
  const auto tuning =
      drillkit::control::DrawEnsemble(model, column, ranges, 1, drillkit::control::DrawSet::kTuning,
                                      static_cast<std::size_t>(plants));
  const auto reporting = drillkit::control::DrawEnsemble(
      model, column, ranges, 1, drillkit::control::DrawSet::kReporting, 200);
  std::printf(
      "\ntune_bench: ensemble of %d plants (seed 1, figure 8.3's column at 20-130 rev/min), "
      "same search\n",
      plants);
  same = TimeSearch(model, tuning, repeats, runs) && same;
  const drillkit::control::Gains& best = runs.back().best;
  const auto in_sample = drillkit::control::Evaluator(
      model, tuning, drillkit::sim::ControllerKind::kScheduled, {}, 2)(best);
  const auto out_of_sample = drillkit::control::Evaluator(
      model, reporting, drillkit::sim::ControllerKind::kScheduled, {}, 2)(best);
  std::printf(
      "targets met: %d of %d tuning plants (in-sample), %d of 200 reporting plants "
      "(out-of-sample)\n",
      Meeting(in_sample), plants, Meeting(out_of_sample));
  return same ? 0 : 1;
}
