#include "pipeline/spectra.h"

#include <algorithm>
#include <cmath>

#include "acquisition/channel_map.h"
#include "acquisition/recording.h"
#include "core/error.h"

namespace drillkit::pipeline {
namespace {

bool IsVibration(acquisition::Quantity q) {
  using acquisition::Quantity;
  return q == Quantity::kVibrationAxial || q == Quantity::kVibrationTransverse ||
         q == Quantity::kVibrationLongitudinal;
}

}  // namespace

LogSpectra Spectra(const SpectrumRequest& o) {
  const std::string map_path = acquisition::ResolveChannelMap(o.log, o.map_path);
  acquisition::ReaderOptions reader_options;
  reader_options.watch_health = false;  // a spectrum needs the samples, not their judgement
  acquisition::RecordingReader reader(o.log, acquisition::ReadChannelMap(map_path), map_path, {},
                                      "a spectrum", reader_options);
  const double fs = reader.info().sample_rate_hz;
  if (reader.info().depth_indexed) {
    throw InputError(o.log, "index", "expected a time-indexed recording for a spectrum");
  }
  // The channels: those named, or every vibration axis the map has.
  std::vector<std::size_t> picked;
  for (std::size_t c = 0; c < reader.channels().size(); ++c) {
    const auto& channel = reader.channels()[c];
    const bool named =
        std::find(o.channels.begin(), o.channels.end(), channel.name) != o.channels.end();
    if (o.channels.empty() ? IsVibration(channel.quantity) : named) picked.push_back(c);
  }
  for (const std::string& name : o.channels) {
    bool found = false;
    for (const auto& channel : reader.channels()) found = found || channel.name == name;
    if (!found) throw InputError(map_path, "channels", "expected a channel named " + name);
  }
  if (picked.empty()) {
    throw InputError(map_path, "channels",
                     "expected a vibration channel, or name the channels with --channel");
  }
  // A segment longer than the recording (or than 2^24 samples, a 128 MB FFT) leaves no whole
  // segment to average.
  const std::int64_t frames = reader.info().frames;
  if (!(o.segment_s * fs <= 16777216.0) ||
      (frames > 0 && o.segment_s * fs > static_cast<double>(frames))) {
    throw InputError("--segment-s", std::to_string(o.segment_s),
                     "expected a segment of at most the recording's length and 2^24 samples");
  }
  filters::WelchSettings settings;
  settings.segment_length = static_cast<std::size_t>(std::llround(o.segment_s * fs));
  settings.overlap = static_cast<std::size_t>(
      std::llround(o.overlap * static_cast<double>(settings.segment_length)));
  settings.window = o.window;
  std::vector<filters::WelchEstimator> estimators;
  try {
    for (std::size_t i = 0; i < picked.size(); ++i) estimators.emplace_back(fs, settings);
  } catch (const Error& e) {
    throw InputError("--segment-s", std::to_string(o.segment_s),
                     std::string("expected ") + e.what());
  }
  acquisition::Block block;
  while (reader.Next(block)) {
    for (std::size_t i = 0; i < picked.size(); ++i) estimators[i].Add(block.channels[picked[i]]);
  }
  std::vector<filters::Spectrum> spectra;
  for (const auto& e : estimators) {
    try {
      spectra.push_back(e.Result());
    } catch (const Error& error) {
      throw NoResultError(o.log + ": " + error.what());
    }
  }
  LogSpectra out;
  out.sample_rate_hz = fs;
  out.settings = settings;
  for (std::size_t i = 0; i < picked.size(); ++i) {
    const auto& channel = reader.channels()[picked[i]];
    out.channels.push_back({channel.name, channel.unit, std::move(spectra[i])});
  }
  return out;
}

}  // namespace drillkit::pipeline
