#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "regression/observation.h"

namespace drillkit::regression {

// A table of observations, one kind of W: what `drillkit observe` writes and `drillkit fit`
// reads (docs/formats.md, "Observations").
struct ObservationTable {
  ObservedQuantities quantities;
  std::vector<std::string> logs;  // the log (file name) of each row
  std::vector<Observation> rows;
};

// The table's number columns in the order the CSV writes them (after log, state, test,
// stepped and, between depth_to_ft and W, rock), each named as ColumnsFor names W and the
// rotation load, with its place in an Observation: one definition for the CSV and for
// columnar callers (the Python module's DataFrames).
struct ObservationNumberColumn {
  std::string name;
  double (*get)(const Observation&);
  void (*set)(Observation&, double);
  bool whole = false;  // a count (samples): a whole number from 0 to 1e9
};
std::vector<ObservationNumberColumn> NumberColumns(const ObservedQuantities& quantities);
// Where rock sits among them: before this many number columns.
inline constexpr std::size_t kNumberColumnsBeforeRock = 5;

void WriteObservationsCsv(const ObservationTable& table, std::ostream& out);

// Reads a table drillkit wrote: the header names the W quantity (feed_psi or wob_klbf).
// Throws drillkit::InputError naming the file, the line and the column for a missing
// column, a cell that is not a number, or a row of the wrong width.
ObservationTable ReadObservationsCsv(const std::string& path);

// A user's own table: which column holds what, and in which unit. Read from a
// `drillkit.observation-columns/1` file:
//   {"schema": "drillkit.observation-columns/1",
//    "w": {"column": "WOB", "quantity": "weight_on_bit", "unit": "lbf"},
//    "rpm": {"column": "RPM"}, "rate": {"column": "ROP data", "unit": "ft/hr"},
//    "rock": ["name", "NOB"]}
// rock: one column or several (their cells joined with "/": a test series per bit);
// optional: "rotation" {column, quantity rotation_pressure|torque, unit}, "dist" {column,
// unit} (the rotation load less friction), "depth" {column, unit}, "test" and "stepped"
// columns. Header names are compared with surrounding spaces and a byte-order mark removed.
struct ColumnSpec {
  std::string column;
  double factor = 1.0;  // to drillkit's internal unit
  double offset = 0.0;
};
struct ObservationColumnMap {
  acquisition::Quantity w_quantity = acquisition::Quantity::kFeedPressure;
  acquisition::Quantity rotation_quantity = acquisition::Quantity::kRotationPressure;
  ColumnSpec w, rpm, rate;
  std::vector<std::string> rock;
  std::optional<ColumnSpec> rotation, dist, depth;
  std::optional<std::string> test, stepped;
};
ObservationColumnMap ReadObservationColumnMap(const std::string& path);
ObservationTable ReadObservationsCsv(const std::string& path, const ObservationColumnMap& map);

}  // namespace drillkit::regression
