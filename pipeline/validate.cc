#include "pipeline/validate.h"

#include "acquisition/channel_map.h"
#include "core/error.h"
#include "regression/analysis_series.h"

namespace drillkit::pipeline {

validation::ReplaySummary ValidateLog(const std::string& log,
                                      const std::string& map_path,
                                      const model::DrillModel& model,
                                      const model::Strata& strata,
                                      const validation::Replayer::SampleSink& each) {
  regression::SeriesSettings settings;
  settings.friction = model.rotation_friction;
  // The replay reads no other channel than the set-points.
  settings.others = {acquisition::Quantity::kFeedSetpoint,
                     acquisition::Quantity::kRotarySpeedSetpoint};
  const std::string map_file = acquisition::ResolveChannelMap(log, map_path);
  const auto reader =
      regression::OpenSeriesReader(log, acquisition::ReadChannelMap(map_file), map_file);
  validation::Replayer replayer(model, strata, each);
  regression::StreamSeries(*reader, map_file, settings, replayer);
  return replayer.Finish();
}

void RequireStrataRocks(const model::DrillModel& model,
                        const std::string& model_path,
                        const model::Strata& strata,
                        const std::string& strata_path) {
  for (const auto& layer : strata.layers()) {
    if (!model.rocks.count(layer.rock_id)) {
      throw InputError(strata_path, "layers",
                       "expected rocks the model has; " + model_path + " has no " + layer.rock_id);
    }
  }
}

}  // namespace drillkit::pipeline
