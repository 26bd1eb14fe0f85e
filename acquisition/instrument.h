#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "acquisition/channel_map.h"

namespace drillkit::acquisition {

struct InstrumentSettings {
  int adc_bits = 12;  // the RTI-815 of section 5.1.1
  std::uint64_t seed = 1;
  // Transducer noise, one standard deviation in the quantity's internal unit, added before
  // the calibration is inverted. 0 for a quantity not listed.
  double feed_psi = 4.0;
  double rot_psi = 8.0;
  double rpm = 0.4;
  double head_ft = 0.003;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// The inverse of RecordingReader: physical values through each channel's calibration back
// to volts, with transducer noise and A/D quantisation to `adc_bits` over +- full scale,
// as normalised samples ready for a RecordingWriter.
class Instrument {
 public:
  // `map` must give every channel an index; the recording has `channels` channels.
  Instrument(const ChannelMap& map, int channels, InstrumentSettings settings = {});

  // physical[i] is the value of map.channels[i] in the quantity's internal unit; frozen[i]
  // makes channel i repeat its last sample (a dead transducer). Fills one interleaved frame.
  void Record(std::span<const double> physical,
              std::span<const bool> frozen,
              std::span<double> frame);

 private:
  struct Channel {
    int index;
    double full_scale_volts;
    double noise;
    double retention_psi;
    UnitConversion to_internal;
    const Calibration* calibration;
    double last = 0.0;
  };
  std::vector<Channel> channels_;
  double levels_;  // quantisation levels per full scale
  std::mt19937_64 random_;
};

}  // namespace drillkit::acquisition
