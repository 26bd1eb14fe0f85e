#include "acquisition/field_layout.h"

namespace drillkit::acquisition {
namespace {

ChannelSpec Linear(
    int index, Quantity quantity, const std::string& unit, double gain, double offset = 0.0) {
  ChannelSpec c;
  c.index = index;
  c.quantity = quantity;
  c.name = std::string(QuantityName(quantity));
  c.unit = unit;
  c.calibration.kind = Calibration::Kind::kLinear;
  c.calibration.gain = gain;
  c.calibration.offset = offset;
  return c;
}

}  // namespace

int ChannelCount(FieldLayout layout) {
  return layout == FieldLayout::kField ? 8 : 16;
}

ChannelMap FieldTestChannelMap(FieldLayout layout, double sample_rate_hz, const RigFacts& rig) {
  ChannelMap map;
  map.sample_rate_hz = sample_rate_hz;
  map.channel_count = ChannelCount(layout);
  map.full_scale_volts = 10.0;
  map.rig = rig;
  ChannelSpec feed = Linear(0, Quantity::kFeedPressure, "psi", 500.0);
  feed.minus_retention = true;
  map.channels.push_back(feed);
  map.channels.push_back(Linear(1, Quantity::kRotationPressure, "psi", 500.0));
  ChannelSpec speed = Linear(2, Quantity::kRotarySpeed, "rpm", 1.0);
  speed.calibration.kind = Calibration::Kind::kPulse;
  speed.calibration.hz_per_volt = 100.0;
  speed.calibration.pulses_per_rev = 78.0;
  map.channels.push_back(speed);
  map.channels.push_back(Linear(3, Quantity::kHeadPosition, "in", 50.0));
  map.channels.push_back(Linear(4, Quantity::kRotarySpeedSetpoint, "rpm", 15.0));
  map.channels.push_back(Linear(5, Quantity::kVibrationAxial, "g", 1.0));
  map.channels.push_back(Linear(6, Quantity::kVibrationTransverse, "g", 1.0));
  map.channels.push_back(Linear(7, Quantity::kBailingAirPressure, "psi", 20.0));
  if (layout == FieldLayout::kFull) {
    ChannelSpec setpoint = Linear(8, Quantity::kFeedSetpoint, "psi", 500.0);
    map.channels.push_back(setpoint);
    map.channels.push_back(Linear(9, Quantity::kVibrationLongitudinal, "g", 1.0));
    for (int i = 10; i < 16; ++i) {
      ChannelSpec unused = Linear(i, Quantity::kUnused, "", 1.0);
      unused.name = "spare_" + std::to_string(i);
      map.channels.push_back(unused);
    }
  }
  return map;
}

}  // namespace drillkit::acquisition
