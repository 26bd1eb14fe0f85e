#pragma once

#include <string>

#include "model/drill_model.h"
#include "model/strata.h"
#include "validation/replay.h"

namespace drillkit::pipeline {

// A log replayed through the plant of `model` as `drillkit validate` runs it (section 8.1):
// its 10 Hz analysis series derived through `map_path` (empty: the sidecar) with P_dist from
// the model's friction line (eq 5.9) and streamed through a validation::Replayer, each sample
// given to `each` and none kept, so a long log's replay holds a few seconds of rows.
// `model` has its laws in feed pressure (model::InFeedPressure). Prints nothing.
validation::ReplaySummary ValidateLog(const std::string& log,
                                      const std::string& map_path,
                                      const model::DrillModel& model,
                                      const model::Strata& strata,
                                      const validation::Replayer::SampleSink& each = {});

// Throws drillkit::InputError naming `strata_path` when a layer's rock is not in the model
// (named by `model_path`), before any log is read.
void RequireStrataRocks(const model::DrillModel& model,
                        const std::string& model_path,
                        const model::Strata& strata,
                        const std::string& strata_path);

}  // namespace drillkit::pipeline
