#pragma once

#include <cstdint>
#include <string>

#include "acquisition/channel_map.h"
#include "acquisition/field_layout.h"
#include "model/drill_model.h"
#include "model/strata.h"
#include "sim/protocol.h"
#include "sim/synth.h"

namespace drillkit::cli {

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
// instruments (acquisition::Instrument, the layout's channel map) into `path`, atomically.
// The map and the truth are returned for the caller to write beside it.
SynthRecording WriteSyntheticRecording(const model::DrillModel& model,
                                       const model::Strata& strata,
                                       const sim::Protocol& protocol,
                                       const SynthRecordingOptions& options,
                                       const std::string& path);

}  // namespace drillkit::cli
