// The simulator driven by a fuzzed model and scenario: the input is a JSON array
// [model, scenario]. Either is refused with a drillkit::Error, or the run ends (its length
// bounded here to 20 simulated seconds) with every recorded value finite.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/json_reader.h"
#include "model/model_file.h"
#include "sim/scenario_file.h"
#include "sim/simulation.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto document = drillkit::ParseJson(drillkit::fuzz::Text(data, size), "fuzz.json");
    if (!document.is_array() || document.size() != 2 || drillkit::fuzz::NamesAFile(document[1])) {
      return 0;
    }
    const auto model = drillkit::model::ModelFromJson(document[0], "fuzz.json[0]");
    auto scenario = drillkit::sim::ScenarioFromJson(document[1], "fuzz.json[1]");
    for (const auto& layer : scenario.strata.layers()) {
      if (!model.rocks.contains(layer.rock_id)) return 0;
    }
    if (scenario.known_strata) {
      for (const auto& layer : scenario.known_strata->layers()) {
        if (!model.rocks.contains(layer.rock_id)) return 0;
      }
    }
    scenario.stop_time_s = std::min(scenario.stop_time_s, 20.0);
    scenario.plant.step_s = std::max(scenario.plant.step_s, 1e-3);
    const auto result = drillkit::sim::Simulate(model, scenario);
    for (const auto& s : result.samples) {
      if (!std::isfinite(s.depth_ft) || !std::isfinite(s.feed_psi) || !std::isfinite(s.rot_psi) ||
          !std::isfinite(s.rate_ft_per_hr)) {
        std::abort();
      }
    }
  } catch (const drillkit::Error&) {
  }
  return 0;
}
