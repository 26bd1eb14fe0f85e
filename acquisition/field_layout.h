#pragma once

#include "acquisition/channel_map.h"

namespace drillkit::acquisition {

// The instrumentation of the Delta Mine field tests (sections 4.2-4.3) as a channel map,
// with plausible transducer ranges over +-10 V:
//   feed: chamber pressure P_a, 0-5000 psi over 0-10 V, W = P_a - 200 psi (eq. 4.5);
//   rotation: differential P_in - P_out, 0-5000 psi over 0-10 V;
//   rotary speed: 78-tooth pick-up through a 100 Hz/V frequency-to-voltage converter;
//   head position: 500 in string potentiometer over 0-10 V;
//   rotary speed set-point: linear displacement transducer, 0-150 rev/min over 0-10 V;
//   vibration: +-10 g accelerometers, 1 g/V; bailing air: 0-200 psi over 0-10 V.
enum class FieldLayout {
  kField,  // 8 channels, as recorded in the field: no feed set-point (the knob was not
           // monitored), axial and transverse vibration; fits FLAC
  kFull,   // 16 channels like the TEAC DAT: all of the above, the feed set-point and the
           // longitudinal vibration, the rest unused
};
ChannelMap FieldTestChannelMap(FieldLayout layout, double sample_rate_hz, const RigFacts& rig);
int ChannelCount(FieldLayout layout);

}  // namespace drillkit::acquisition
