#pragma once

#include <functional>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace drillkit {

// The units drillkit's outputs are written in: its own (the thesis's: psi, ft, ft/hr, in/rev,
// klbf, ft-lbf; rev/min, s and g in both), or SI where users work in it (kPa, m, m/hr,
// mm/rev, kN, kN-m). The analysis runs in drillkit's units either way; only what is written
// is converted.
enum class UnitSystem { kDrillkit, kSi };

// The definitions every conversion of drillkit's is made from: the foot and the inch
// exactly, the pound-force as the standard gravity on the avoirdupois pound.
inline constexpr double kMetresPerFoot = 0.3048;
inline constexpr double kNewtonsPerPoundForce = 4.4482216152605;
inline constexpr double kKilopascalsPerPsi =
    kNewtonsPerPoundForce / (kMetresPerFoot / 12.0 * kMetresPerFoot / 12.0) / 1000.0;
inline constexpr double kNewtonMetresPerFootPoundForce = kNewtonsPerPoundForce * kMetresPerFoot;

// "drillkit" or "si"; nullopt for another name.
std::optional<UnitSystem> UnitSystemFromName(std::string_view name);

// A column named with its unit as drillkit writes it (`feed_psi`, `depth_from_ft`,
// `rate_ft_per_hr`, `torque_ft_lbf`) in SI: the name with the SI unit and the factor its
// values are multiplied by (`feed_kpa`, 6.894757...). A name without a converted unit
// (`rpm`, `time_s`, `rock`) is kept with factor 1.
struct ConvertedColumn {
  std::string name;
  double factor = 1.0;
};
ConvertedColumn ColumnInSi(const std::string& name);
// The inverse: an SI column name (`feed_kpa`) as drillkit names it (`feed_psi`), with the
// factor that brings its values back; a name without an SI unit is kept with factor 1.
ConvertedColumn ColumnFromSi(const std::string& name);

// Writes the CSV that `write` makes (a header, then records) in `units`: as it is for
// drillkit's, or with every column ColumnInSi converts renamed and its numbers multiplied
// (10 significant digits); empty and text cells are kept. Converts each record as it is
// written, so a long CSV is never held whole.
void WriteCsvIn(UnitSystem units,
                std::ostream& out,
                const std::function<void(std::ostream&)>& write);

}  // namespace drillkit
