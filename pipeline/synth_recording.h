#pragma once

#include <cstdint>
#include <string>

#include "acquisition/channel_map.h"
#include "acquisition/field_layout.h"
#include "core/output_set.h"
#include "model/drill_model.h"
#include "model/strata.h"
#include "sim/protocol.h"
#include "sim/synth.h"

namespace drillkit::pipeline {

struct SynthRecordingOptions {
  acquisition::FieldLayout layout = acquisition::FieldLayout::kField;
  std::uint64_t seed = 1;
  double deck_height_ft = 3.0;
};

struct SynthRecording {
  acquisition::ChannelMap map;
  sim::SynthTruth truth;
};

// Drives the plant through `protocol` (sim::Synthesize) and records it through the field
// instruments (acquisition::Instrument, the layout's channel map) into `path`: through
// `outputs`, to appear when the caller commits it with the map and the truth it writes beside
// it, or (nullptr) atomically on its own. The map and the truth are returned.
SynthRecording WriteSyntheticRecording(const model::DrillModel& model,
                                       const model::Strata& strata,
                                       const sim::Protocol& protocol,
                                       const SynthRecordingOptions& options,
                                       const std::string& path,
                                       OutputSet* outputs = nullptr);

}  // namespace drillkit::pipeline
