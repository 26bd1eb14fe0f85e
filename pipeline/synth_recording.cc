#include "pipeline/synth_recording.h"

#include <cmath>
#include <memory>
#include <span>
#include <vector>

#include "acquisition/instrument.h"
#include "acquisition/recording_writer.h"

namespace drillkit::pipeline {
namespace {

double Physical(acquisition::Quantity quantity, const sim::FieldFrame& f) {
  using acquisition::Quantity;
  switch (quantity) {
    case Quantity::kFeedPressure:
      return f.feed_psi;
    case Quantity::kRotationPressure:
      return f.rot_psi;
    case Quantity::kRotarySpeed:
      return f.rpm;
    case Quantity::kHeadPosition:
      return f.head_travel_ft;
    case Quantity::kRotarySpeedSetpoint:
      return f.rpm_setpoint;
    case Quantity::kFeedSetpoint:
      return f.feed_setpoint_psi;
    case Quantity::kVibrationAxial:
      return f.vibration_axial_g;
    case Quantity::kVibrationTransverse:
      return f.vibration_transverse_g;
    case Quantity::kVibrationLongitudinal:
      return f.vibration_longitudinal_g;
    case Quantity::kBailingAirPressure:
      return f.bailing_air_psi;
    default:
      return 0.0;
  }
}

}  // namespace

SynthRecording WriteSyntheticRecording(const model::DrillModel& model,
                                       const model::Strata& strata,
                                       const sim::Protocol& protocol,
                                       const SynthRecordingOptions& options,
                                       const std::string& path,
                                       OutputSet* outputs) {
  acquisition::RigFacts rig;
  rig.rod_length_ft = model.rig.rod_length_ft;
  rig.bit_diameter_in = model.rig.bit_diameter_in;
  rig.longest_insert_in = model.rig.longest_insert_in;
  rig.deck_height_ft = options.deck_height_ft;
  rig.initial_rods = static_cast<int>(std::floor(
                         (protocol.start_depth_ft + options.deck_height_ft) / rig.rod_length_ft)) +
                     1;
  SynthRecording out;
  out.map = acquisition::FieldTestChannelMap(options.layout, protocol.sample_rate_hz, rig);
  const acquisition::ChannelMap& map = out.map;
  const int width = acquisition::ChannelCount(options.layout);
  acquisition::RecordingWriter writer(path, width, protocol.sample_rate_hz, outputs);
  acquisition::InstrumentSettings instrument_settings;
  instrument_settings.seed = options.seed + 1;
  acquisition::Instrument instrument(map, width, instrument_settings);
  std::vector<double> physical(map.channels.size());
  const std::unique_ptr<bool[]> frozen(new bool[map.channels.size()]());
  std::vector<double> buffer;
  std::vector<double> frame(static_cast<std::size_t>(width));
  const std::size_t flush_frames = 4096;
  sim::SynthSettings settings;
  settings.seed = options.seed;
  settings.deck_height_ft = options.deck_height_ft;
  out.truth = sim::Synthesize(model, strata, protocol, settings, [&](const sim::FieldFrame& f) {
    for (std::size_t i = 0; i < map.channels.size(); ++i) {
      physical[i] = Physical(map.channels[i].quantity, f);
      frozen[i] = map.channels[i].quantity == acquisition::Quantity::kBailingAirPressure &&
                  f.bailing_air_dead;
    }
    instrument.Record(physical, std::span<const bool>(frozen.get(), map.channels.size()), frame);
    buffer.insert(buffer.end(), frame.begin(), frame.end());
    if (buffer.size() >= flush_frames * frame.size()) {
      writer.Write(buffer);
      buffer.clear();
    }
  });
  writer.Write(buffer);
  writer.Close();
  return out;
}

}  // namespace drillkit::pipeline
