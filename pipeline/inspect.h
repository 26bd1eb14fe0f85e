#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "acquisition/recording.h"

namespace drillkit::pipeline {

// The finite values of a channel: their range and mean.
struct ValueRange {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  std::int64_t finite = 0;

  void Add(double v);
  double Mean() const { return finite ? sum / static_cast<double>(finite) : 0.0; }
};

struct ChannelSummary {
  acquisition::OutputChannel channel;
  ValueRange range;
  std::vector<acquisition::InvalidSpan> invalid;  // the health watch's spans
};

// What `drillkit inspect` tells of a recording read through its map: the source, each
// channel's range and health, and the rebuilt depth with its rod changes.
struct RecordingSummary {
  acquisition::SourceInfo info;
  std::string map_file;
  acquisition::RigFacts rig;  // the map's
  std::vector<ChannelSummary> channels;
  std::vector<std::string> warnings;  // the reader's
  std::int64_t samples = 0;
  double first_index = std::numeric_limits<double>::quiet_NaN();  // s or ft
  double last_index = std::numeric_limits<double>::quiet_NaN();
  acquisition::DepthSource depth_source = acquisition::DepthSource::kNone;
  ValueRange bit_depth_ft, hole_depth_ft;  // where the recording has a depth source
  std::int64_t on_bottom_samples = 0;
  std::vector<acquisition::RodChange> rod_changes;
};

// Reads the recording once through `map_path` (empty: the sidecar); the reader's errors.
RecordingSummary SummarizeRecording(const std::string& path, const std::string& map_path);

}  // namespace drillkit::pipeline
