#include "core/units.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "core/csv.h"

namespace drillkit {
namespace {

struct UnitSuffix {
  std::string_view drillkit;
  std::string_view si;
  double factor;
};

// Longest first, so that `_ft_per_hr` is not taken for `_hr` nor `_ft_lbf` for `_lbf`.
constexpr std::array<UnitSuffix, 7> kSuffixes = {{
    {"_ft_per_hr", "_m_per_hr", kMetresPerFoot},
    {"_in_per_rev", "_mm_per_rev", kMetresPerFoot / 12.0 * 1000.0},
    {"_ft_lbf", "_kn_m", kNewtonMetresPerFootPoundForce / 1000.0},
    {"_klbf", "_kn", kNewtonsPerPoundForce},
    {"_psi", "_kpa", kKilopascalsPerPsi},
    {"_ft", "_m", kMetresPerFoot},
    {"_in", "_mm", kMetresPerFoot / 12.0 * 1000.0},
}};

bool EndsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

}  // namespace

std::optional<UnitSystem> UnitSystemFromName(std::string_view name) {
  if (name == "drillkit") return UnitSystem::kDrillkit;
  if (name == "si") return UnitSystem::kSi;
  return std::nullopt;
}

ConvertedColumn ColumnInSi(const std::string& name) {
  for (const UnitSuffix& s : kSuffixes) {
    if (EndsWith(name, s.drillkit)) {
      return {name.substr(0, name.size() - s.drillkit.size()) + std::string(s.si), s.factor};
    }
  }
  return {name, 1.0};
}

ConvertedColumn ColumnFromSi(const std::string& name) {
  const UnitSuffix* best = nullptr;
  for (const UnitSuffix& s : kSuffixes) {
    if (EndsWith(name, s.si) && (best == nullptr || s.si.size() > best->si.size())) best = &s;
  }
  if (best == nullptr) return {name, 1.0};
  return {name.substr(0, name.size() - best->si.size()) + std::string(best->drillkit),
          1.0 / best->factor};
}

void WriteCsvIn(UnitSystem units,
                std::ostream& out,
                const std::function<void(std::ostream&)>& write) {
  if (units == UnitSystem::kDrillkit) {
    write(out);
    return;
  }
  std::stringstream text;
  write(text);
  CsvReader reader(text, "the CSV written");
  std::vector<std::string> fields;
  if (!reader.Next(fields)) return;
  std::vector<double> factors;
  for (std::string& field : fields) {
    const ConvertedColumn column = ColumnInSi(field);
    field = column.name;
    factors.push_back(column.factor);
  }
  WriteCsvRecord(out, fields);
  char number[32];
  while (reader.Next(fields)) {
    for (std::size_t i = 0; i < fields.size() && i < factors.size(); ++i) {
      if (factors[i] == 1.0 || fields[i].empty()) continue;
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(fields[i].c_str(), &end);
      if (end != fields[i].c_str() + fields[i].size() || errno != 0) continue;  // text
      std::snprintf(number, sizeof number, "%.10g", value * factors[i]);
      fields[i] = number;
    }
    WriteCsvRecord(out, fields);
  }
}

}  // namespace drillkit
