#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace drillkit::acquisition {

// What a recorded channel measures (section 4.2). The rotation pressure is either one
// differential channel or an inlet and an outlet channel that the reader subtracts
// (P_rot = P_in - P_out, eq. 4.11).
enum class Quantity {
  kFeedPressure,            // W, psi (eq. 4.5: the chamber pressure less the retention)
  kRotationPressure,        // P_rot, psi
  kRotationPressureInlet,   // P_in, psi
  kRotationPressureOutlet,  // P_out, psi
  kRotarySpeed,             // N, rev/min
  kHeadPosition,            // motor head travel down the mast, ft
  kRotarySpeedSetpoint,     // N_ref, rev/min
  kFeedSetpoint,            // W_ref, psi
  kVibrationAxial,          // g
  kVibrationTransverse,     // g
  kVibrationLongitudinal,   // g
  kBailingAirPressure,      // psi
  // Quantities of other rigs' loggers (MWD, well logs):
  kWeightOnBit,      // klbf
  kTorque,           // ft lbf
  kPenetrationRate,  // ft/hr, when the logger derives it
  kHoleDepth,        // ft, when the logger derives it
  kBitDepth,         // ft below the collar, when the logger derives it
  kVoice,            // the operator's spoken comments (section 4.3.1)
  kUnused,
};

// The file name of a quantity ("feed_pressure") and back.
std::string_view QuantityName(Quantity quantity);
std::optional<Quantity> QuantityFromName(std::string_view name);
// All names, comma separated, for messages.
std::string QuantityNames();

// drillkit's internal unit for a quantity ("psi", "rpm", "ft", "g", "" for voice/unused).
std::string_view InternalUnit(Quantity quantity);

// Factor and offset from `unit` to the quantity's internal unit, value_internal =
// factor * value + offset: psi from psi, kPa, MPa, bar; rpm from rpm, rev/min, Hz (rev/s);
// ft from ft, in, m, cm, mm; g from g, m/s2; klbf from klbf, lbf, kN, kkgf, t; ft lbf from
// ft lbf, kN.m, N.m; ft/hr from ft/hr, ft/h, m/h, m/hr, ft/min, cm/min, m/min. Empty when the unit
// is unknown or does not fit the quantity.
struct UnitConversion {
  double factor = 1.0;
  double offset = 0.0;
};
std::optional<UnitConversion> ConversionToInternal(Quantity quantity, std::string_view unit);
// The units ConversionToInternal accepts for `quantity`, its internal unit first (empty for
// voice and unused, which take any).
std::vector<std::string> AcceptedUnits(Quantity quantity);
// The same as one line for messages: "ft, in, m, cm, mm".
std::string AcceptedUnitList(Quantity quantity);
// The accepted unit that `unit` spells in other letter case ("RPM" -> "rpm", "KPA" -> "kPa"),
// or empty.
std::optional<std::string> AcceptedSpelling(Quantity quantity, std::string_view unit);

}  // namespace drillkit::acquisition
