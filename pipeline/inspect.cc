#include "pipeline/inspect.h"

#include <algorithm>
#include <cmath>

#include "acquisition/channel_map.h"

namespace drillkit::pipeline {

void ValueRange::Add(double v) {
  if (!std::isfinite(v)) return;
  low = std::min(low, v);
  high = std::max(high, v);
  sum += v;
  ++finite;
}

RecordingSummary SummarizeRecording(const std::string& path, const std::string& map_path) {
  RecordingSummary s;
  s.map_file = acquisition::ResolveChannelMap(path, map_path);
  const acquisition::ChannelMap map = acquisition::ReadChannelMap(s.map_file);
  acquisition::RecordingReader reader(path, map, s.map_file);
  s.info = reader.info();
  s.rig = map.rig;
  for (const acquisition::OutputChannel& channel : reader.channels()) {
    s.channels.push_back({channel, {}, {}});
  }
  acquisition::Block block;
  while (reader.Next(block)) {
    if (std::isnan(s.first_index) && !block.index.empty()) s.first_index = block.index.front();
    if (!block.index.empty()) s.last_index = block.index.back();
    for (std::size_t c = 0; c < s.channels.size(); ++c) {
      for (const double v : block.channels[c]) s.channels[c].range.Add(v);
    }
    for (std::size_t k = 0; k < block.bit_depth_ft.size(); ++k) {
      s.bit_depth_ft.Add(block.bit_depth_ft[k]);
      s.hole_depth_ft.Add(block.hole_depth_ft[k]);
      s.on_bottom_samples += block.on_bottom[k] ? 1 : 0;
    }
  }
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    s.channels[c].invalid = reader.health()[c].spans();
  }
  s.warnings = reader.warnings();
  s.samples = reader.samples_read();
  s.depth_source = reader.depth_source();
  s.rod_changes = reader.rod_changes();
  return s;
}

}  // namespace drillkit::pipeline
