#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "model/model_file.h"
#include "pipeline/actuators.h"
#include "pipeline/fitted_model.h"
#include "pipeline/observe_logs.h"
#include "regression/rock_fits.h"

// Using only the installed headers and libraries:
//   consumer MODEL                 prints the Sandy Shale penetration-rate exponent of MODEL;
//   consumer MODEL STRATA LOG...   fits the logs as `drillkit fit LOG... --strata STRATA
//                                  --base MODEL -o FILE` does and prints the model's JSON.
int main(int argc, char** argv) {
  using namespace drillkit;
  if (argc < 2) return 2;
  const model::DrillModel base = model::ReadModelFile(argv[1]);
  if (argc == 2) {
    std::cout << base.RockById("sandy_shale").penetration_rate.x << '\n';
    return 0;
  }
  if (argc < 4) return 2;
  const model::Strata strata = model::ReadStrataFile(argv[2]);
  const std::vector<std::string> logs(argv + 3, argv + argc);
  const pipeline::ObservedLogs observed = pipeline::ObserveLogs(
      {logs, "", {}, {}, pipeline::KnownFriction{base.rotation_friction, argv[1]}, true}, strata);
  regression::FitSettings settings;
  settings.longest_insert_in = base.rig.longest_insert_in;
  const regression::SteadyStateFits fits = regression::FitSteadyState(observed.table, settings);
  const pipeline::IdentifiedActuators actuators =
      pipeline::IdentifyActuators(observed.dynamics, base.feed_actuator.delay_s);
  pipeline::ModelBuildSettings build;
  build.base_path = argv[1];
  for (const model::Layer& layer : strata.layers()) build.strata_rocks.insert(layer.rock_id);
  const pipeline::FittedModel fitted = pipeline::BuildModel(base, fits, observed, actuators, build);
  std::cout << model::ModelToJson(fitted.model).dump(2) << '\n';
  return 0;
}
