#include "acquisition/quantity.h"

#include <array>
#include <cctype>
#include <utility>

#include "core/units.h"

namespace drillkit::acquisition {
namespace {

struct Entry {
  Quantity quantity;
  std::string_view name;
  std::string_view unit;
};

constexpr std::array<Entry, 19> kQuantities = {{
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
    {Quantity::kBitDepth, "bit_depth", "ft"},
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

namespace {

struct UnitEntry {
  std::string_view internal;
  std::string_view unit;
  double factor;
};

// Every unit drillkit converts, by the internal unit it converts to.
constexpr std::array<UnitEntry, 25> kUnits = {{
    {"psi", "kPa", 1.0 / kKilopascalsPerPsi},
    {"psi", "MPa", 1000.0 / kKilopascalsPerPsi},
    {"psi", "bar", 100.0 / kKilopascalsPerPsi},
    {"psi", "Pa", 1e-3 / kKilopascalsPerPsi},
    {"rpm", "rev/min", 1.0},
    {"rpm", "Hz", 60.0},
    {"rpm", "rev/s", 60.0},
    {"ft", "in", 1.0 / 12.0},
    {"ft", "m", 1.0 / kMetresPerFoot},
    {"ft", "cm", 0.01 / kMetresPerFoot},
    {"ft", "mm", 0.001 / kMetresPerFoot},
    {"g", "m/s2", 1.0 / 9.80665},
    {"g", "m/s^2", 1.0 / 9.80665},
    {"klbf", "lbf", 1e-3},
    {"klbf", "kN", 1.0 / kNewtonsPerPoundForce},
    {"klbf", "kkgf", 2.2046226218},
    {"klbf", "t", 2.2046226218},
    {"ft_lbf", "kN.m", 1000.0 / kNewtonMetresPerFootPoundForce},
    {"ft_lbf", "N.m", 1.0 / kNewtonMetresPerFootPoundForce},
    {"ft/hr", "m/h", 1.0 / kMetresPerFoot},
    {"ft/hr", "ft/min", 60.0},
    {"ft/hr", "cm/min", 0.6 / kMetresPerFoot},
    {"ft/hr", "m/min", 60.0 / kMetresPerFoot},
    {"ft/hr", "m/hr", 1.0 / kMetresPerFoot},
    {"ft/hr", "ft/h", 1.0},
}};

bool SameLetters(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::optional<UnitConversion> ConversionToInternal(Quantity quantity, std::string_view unit) {
  const std::string_view internal = InternalUnit(quantity);
  if (unit == internal || internal.empty()) return UnitConversion{};
  for (const UnitEntry& entry : kUnits) {
    if (entry.internal == internal && entry.unit == unit) return UnitConversion{entry.factor, 0.0};
  }
  return std::nullopt;
}

std::vector<std::string> AcceptedUnits(Quantity quantity) {
  const std::string_view internal = InternalUnit(quantity);
  if (internal.empty()) return {};
  std::vector<std::string> units = {std::string(internal)};
  for (const UnitEntry& entry : kUnits) {
    if (entry.internal == internal) units.emplace_back(entry.unit);
  }
  return units;
}

std::string AcceptedUnitList(Quantity quantity) {
  std::string list;
  for (const std::string& unit : AcceptedUnits(quantity)) list += (list.empty() ? "" : ", ") + unit;
  return list;
}

std::optional<std::string> AcceptedSpelling(Quantity quantity, std::string_view unit) {
  for (const std::string& accepted : AcceptedUnits(quantity)) {
    if (SameLetters(accepted, unit)) return accepted;
  }
  return std::nullopt;
}

}  // namespace drillkit::acquisition
