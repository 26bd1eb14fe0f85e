#pragma once

#include <cstdint>

namespace drillkit {

// The ceilings on what one run may ask of the machine (2 cores, 24 GiB; docs/formats.md,
// "Limits"). Input beyond them is bad input: an InputError naming the limit, before the
// memory or the time is spent. The line and document limits are in core/csv.h and
// core/json_reader.h.

// Samples per channel of one recording or text log: 1e9 is 11.6 days at 1 kHz.
inline constexpr std::int64_t kMaxSamplesPerChannel = 1'000'000'000;

// Plant steps of one simulated run (stop.time_s / plant.step_s): 1e9 is about a minute of
// one core at the simulator's measured 20,000x real time at the 1 ms step.
inline constexpr double kMaxPlantStepsPerRun = 1e9;

// The simulated time of one run, s: 1e5 s (27.8 h) records 1e6 samples at 10 Hz (100 MB).
inline constexpr double kMaxRunSeconds = 1e5;

// Samples one actuator delay line holds (delay_s / plant.step_s): 1e7 is 10 s at 1 us.
inline constexpr double kMaxDelayLineSamples = 1e7;

// A LAS or DIGGS XML file, which are read whole (a LAS file's wrapped steps, an XML tree):
// 512 MiB is years of 1 Hz MWD and a DOM of a few GB.
inline constexpr std::uintmax_t kMaxWholeFileBytes = std::uintmax_t{512} << 20;

}  // namespace drillkit
