#include "acquisition/instrument.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "core/settings_check.h"

namespace drillkit::acquisition {

Instrument::Instrument(const ChannelMap& map, int channels, InstrumentSettings settings)
    : levels_(std::ldexp(1.0, (settings.Validate(), settings.adc_bits) - 1)),
      random_(settings.seed) {
  for (const ChannelSpec& spec : map.channels) {
    if (!spec.index || *spec.index >= channels)
      throw std::logic_error("instrument channel without an index");
    double noise = 0.0;
    switch (spec.quantity) {
      case Quantity::kFeedPressure:
        noise = settings.feed_psi;
        break;
      case Quantity::kRotationPressure:
        noise = settings.rot_psi;
        break;
      case Quantity::kRotarySpeed:
        noise = settings.rpm;
        break;
      case Quantity::kHeadPosition:
        noise = settings.head_ft;
        break;
      default:
        break;
    }
    channels_.push_back({*spec.index, spec.full_scale_volts.value_or(map.full_scale_volts), noise,
                         spec.minus_retention ? map.rig.retention_pressure_psi : 0.0,
                         *ConversionToInternal(spec.quantity, spec.unit), &spec.calibration});
  }
}

void Instrument::Record(std::span<const double> physical,
                        std::span<const bool> frozen,
                        std::span<double> frame) {
  std::normal_distribution<double> unit(0.0, 1.0);
  std::fill(frame.begin(), frame.end(), 0.0);
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    Channel& c = channels_[i];
    if (!frozen[i]) {
      const double value = physical[i] + (c.noise > 0.0 ? c.noise * unit(random_) : 0.0);
      const double in_unit =
          (value + c.retention_psi - c.to_internal.offset) / c.to_internal.factor;
      const double volts = c.calibration->Invert(in_unit);
      // Quantise to the A/D's levels over +- full scale.
      const double code =
          std::clamp(std::round(volts / c.full_scale_volts * levels_), -levels_, levels_ - 1.0);
      c.last = code / levels_;
    }
    frame[static_cast<std::size_t>(c.index)] = c.last;
  }
}

void InstrumentSettings::Validate() const {
  SettingsCheck("instrument")
      .That(adc_bits >= 1 && adc_bits <= 32, "adc_bits", "1 to 32 bits")
      .NonNegative(feed_psi, "feed_psi")
      .NonNegative(rot_psi, "rot_psi")
      .NonNegative(rpm, "rpm")
      .NonNegative(head_ft, "head_ft");
}

}  // namespace drillkit::acquisition
