#include "acquisition/quantity.h"

#include <array>
#include <utility>

namespace drillkit::acquisition {
namespace {

struct Entry {
  Quantity quantity;
  std::string_view name;
  std::string_view unit;
};

constexpr std::array<Entry, 18> kQuantities = {{
    {Quantity::kFeedPressure, "feed_pressure", "psi"},
    {Quantity::kRotationPressure, "rotation_pressure", "psi"},
    {Quantity::kRotationPressureInlet, "rotation_pressure_inlet", "psi"},
    {Quantity::kRotationPressureOutlet, "rotation_pressure_outlet", "psi"},
    {Quantity::kRotarySpeed, "rotary_speed", "rpm"},
    {Quantity::kHeadPosition, "head_position", "ft"},
    {Quantity::kRotarySpeedSetpoint, "rotary_speed_setpoint", "rpm"},
    {Quantity::kFeedSetpoint, "feed_setpoint", "psi"},
    {Quantity::kVibrationAxial, "vibration_axial", "g"},
    {Quantity::kVibrationTransverse, "vibration_transverse", "g"},
    {Quantity::kVibrationLongitudinal, "vibration_longitudinal", "g"},
    {Quantity::kBailingAirPressure, "bailing_air_pressure", "psi"},
    {Quantity::kWeightOnBit, "weight_on_bit", "klbf"},
    {Quantity::kTorque, "torque", "ft_lbf"},
    {Quantity::kPenetrationRate, "penetration_rate", "ft/hr"},
    {Quantity::kHoleDepth, "hole_depth", "ft"},
    {Quantity::kVoice, "voice", ""},
    {Quantity::kUnused, "unused", ""},
}};

const Entry& Find(Quantity quantity) {
  for (const Entry& entry : kQuantities) {
    if (entry.quantity == quantity) return entry;
  }
  return kQuantities.back();
}

}  // namespace

std::string_view QuantityName(Quantity quantity) {
  return Find(quantity).name;
}

std::optional<Quantity> QuantityFromName(std::string_view name) {
  for (const Entry& entry : kQuantities) {
    if (entry.name == name) return entry.quantity;
  }
  return std::nullopt;
}

std::string QuantityNames() {
  std::string names;
  for (const Entry& entry : kQuantities) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

std::string_view InternalUnit(Quantity quantity) {
  return Find(quantity).unit;
}

std::optional<UnitConversion> ConversionToInternal(Quantity quantity, std::string_view unit) {
  const std::string_view internal = InternalUnit(quantity);
  if (unit == internal) return UnitConversion{};
  using Table = std::initializer_list<std::pair<std::string_view, double>>;
  const auto lookup = [&](Table table) -> std::optional<UnitConversion> {
    for (const auto& [name, factor] : table) {
      if (name == unit) return UnitConversion{factor, 0.0};
    }
    return std::nullopt;
  };
  if (internal == "psi") {
    return lookup({{"kPa", 0.1450377377},
                   {"MPa", 145.0377377},
                   {"bar", 14.50377377},
                   {"Pa", 1.450377377e-4}});
  }
  if (internal == "rpm") return lookup({{"rev/min", 1.0}, {"Hz", 60.0}, {"rev/s", 60.0}});
  if (internal == "ft") {
    return lookup(
        {{"in", 1.0 / 12.0}, {"m", 1.0 / 0.3048}, {"cm", 1.0 / 30.48}, {"mm", 1.0 / 304.8}});
  }
  if (internal == "g") return lookup({{"m/s2", 1.0 / 9.80665}, {"m/s^2", 1.0 / 9.80665}});
  if (internal == "klbf") {
    return lookup(
        {{"lbf", 1e-3}, {"kN", 0.2248089431}, {"kkgf", 2.2046226218}, {"t", 2.2046226218}});
  }
  if (internal == "ft_lbf") return lookup({{"kN.m", 737.5621493}, {"N.m", 0.7375621493}});
  if (internal == "ft/hr") {
    return lookup({{"m/h", 1.0 / 0.3048},
                   {"ft/min", 60.0},
                   {"cm/min", 60.0 / 30.48},
                   {"m/min", 60.0 / 0.3048}});
  }
  if (internal.empty()) return UnitConversion{};
  return std::nullopt;
}

}  // namespace drillkit::acquisition
