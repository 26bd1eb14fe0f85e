// Real-time factor of the simulator (simulated seconds per wall second) at the 1 ms step:
// the fig 8.3 run and a 140 ft hole (five rocks, 130 rev/min), each on one core, and the
// same runs batched over every hardware thread. Usage: sim_bench [SOURCE_DIR].
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "model/model_file.h"
#include "sim/scenario_file.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Case {
  std::string name;
  drillkit::sim::Scenario scenario;
  double simulated_s = 0.0;
};

double Seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// Best of `repeats` runs, so a stray interruption does not count.
double OneCoreWallSeconds(const drillkit::model::DrillModel& model, const Case& c, int repeats) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    const auto result = drillkit::sim::Simulate(model, c.scenario, /*record=*/false);
    best = std::min(best, Seconds(Clock::now() - start));
    if (result.end_time_s <= 0.0) std::abort();
  }
  return best;
}

double BatchWallSeconds(const drillkit::model::DrillModel& model,
                        const Case& c,
                        int threads,
                        int runs_per_thread) {
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int r = 0; r < runs_per_thread; ++r) {
        drillkit::sim::Simulate(model, c.scenario, /*record=*/false);
      }
    });
  }
  for (auto& thread : pool) thread.join();
  return Seconds(Clock::now() - start);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : DRILLKIT_SOURCE_DIR;
  const auto model = drillkit::model::ReadModelFile(root + "/samples/models/delta-mine-1990.json");
  std::vector<Case> cases;
  for (const std::string name : {"fig8-3", "test-hole-140ft"}) {
    Case c{name, drillkit::sim::ReadScenarioForModel(root + "/samples/scenarios/" + name + ".json",
                                                     model)};
    c.simulated_s = drillkit::sim::Simulate(model, c.scenario, false).end_time_s;
    cases.push_back(std::move(c));
  }
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("sim_bench: step %.3f ms, controller %.0f Hz, %d hardware threads\n",
              1e3 * cases[0].scenario.plant.step_s, 1.0 / cases[0].scenario.controller.period_s,
              threads);
  std::printf("%-16s %12s %12s %14s %16s %16s\n", "scenario", "simulated s", "steps",
              "1-core wall s", "1-core x realtime", "batch x realtime");
  for (const Case& c : cases) {
    const double one = OneCoreWallSeconds(model, c, 5);
    const int runs = std::max(2, static_cast<int>(2.0 / std::max(one, 1e-4)));
    const double batch = BatchWallSeconds(model, c, threads, runs);
    const double steps = c.simulated_s / c.scenario.plant.step_s;
    std::printf("%-16s %12.1f %12.0f %14.4f %16.0f %16.0f\n", c.name.c_str(), c.simulated_s, steps,
                one, c.simulated_s / one, threads * runs * c.simulated_s / batch);
  }
  return 0;
}
