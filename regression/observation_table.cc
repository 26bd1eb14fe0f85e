#include "regression/observation_table.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

#include "acquisition/number_text.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/suggest.h"
#include "core/units.h"

namespace drillkit::regression {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Trim(std::string text) {
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a byte-order mark
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

// A CSV file read whole (RFC 4180, core/csv.h): its header's columns by name and the data
// rows, with line numbers for messages. A column named twice is refused.
class Csv {
 public:
  explicit Csv(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::error_code error;
      throw InputError(path, "",
                       std::filesystem::exists(path, error) ? "cannot open the observations table"
                                                            : "no such file");
    }
    CsvReader reader(in, path);
    std::vector<std::string> cells;
    while (reader.Next(cells)) {
      for (std::string& cell : cells) cell = Trim(cell);
      if (cells.size() == 1 && cells[0].empty()) continue;
      if (header_.empty()) {
        header_ = cells;
        for (std::size_t c = 0; c < header_.size(); ++c) {
          const auto [it, added] = columns_.emplace(header_[c], c);
          if (!added) {
            throw InputError(path, "line " + std::to_string(reader.line()),
                             "expected each column once, got \"" + header_[c] + "\" as column " +
                                 std::to_string(it->second + 1) + " and column " +
                                 std::to_string(c + 1));
          }
        }
        continue;
      }
      if (cells.size() != header_.size()) {
        throw InputError(path, "line " + std::to_string(reader.line()),
                         "expected " + std::to_string(header_.size()) +
                             " cells as in the header, got " + std::to_string(cells.size()));
      }
      rows_.push_back(cells);
      lines_.push_back(reader.line());
    }
    if (header_.empty()) throw InputError(path, "", "expected a header row, the file is empty");
  }

  std::size_t Column(const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) {
      std::string hint = DidYouMean(name, header_);
      if (hint.empty() && !Has("log")) {
        hint =
            " (a table of your own? map its columns with --columns, docs/formats.md, "
            "\"Observation columns\")";
      }
      throw InputError(path_, "header", "expected a column named \"" + name + "\"" + hint);
    }
    return it->second;
  }
  bool Has(const std::string& name) const { return columns_.count(name) > 0; }
  // A table written with --units si: its columns renamed as drillkit names them, and their
  // numbers brought back to drillkit's units.
  void FromSi() {
    columns_.clear();
    scale_.assign(header_.size(), 1.0);
    for (std::size_t c = 0; c < header_.size(); ++c) {
      const ConvertedColumn column = ColumnFromSi(header_[c]);
      header_[c] = column.name;
      scale_[c] = column.factor;
      columns_.emplace(header_[c], c);
    }
  }
  std::size_t size() const { return rows_.size(); }
  const std::string& Text(std::size_t row, std::size_t column) const { return rows_[row][column]; }
  // A number, NaN for an empty or missing-value cell.
  double Number(std::size_t row, std::size_t column) const {
    const std::string& text = rows_[row][column];
    if (text.empty() || acquisition::IsMissingValue(text)) return kNaN;
    const std::optional<double> v = acquisition::ParseDecimal(text, false);
    if (!v) {
      throw InputError(path_, "line " + std::to_string(lines_[row]) + ", column " + header_[column],
                       "expected a number, got \"" + text + "\"");
    }
    return scale_.empty() ? *v : *v * scale_[column];
  }
  // A whole number from 0 to 1e9 (a test or a sample count), 0 for an empty cell.
  int Count(std::size_t row, std::size_t column) const {
    const double v = Number(row, column);
    if (std::isnan(v)) return 0;
    if (!(v >= 0.0 && v <= 1e9) || v != std::floor(v)) {
      throw InputError(path_, "line " + std::to_string(lines_[row]) + ", column " + header_[column],
                       "expected a whole number from 0 to 1e9, got \"" + rows_[row][column] + "\"");
    }
    return static_cast<int>(v);
  }

 private:
  std::string path_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> columns_;
  std::vector<double> scale_;  // per column, after FromSi; empty: every number as written
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> lines_;
};

}  // namespace

std::vector<ObservationNumberColumn> NumberColumns(const ObservedQuantities& quantities) {
  const ObservationColumns c = ColumnsFor(quantities);
#define DRILLKIT_COLUMN(name, field)                              \
  ObservationNumberColumn {                                       \
    name, [](const Observation& o) -> double { return o.field; }, \
        [](Observation& o, double v) { o.field = v; }             \
  }
  return {
      ObservationNumberColumn{
          "start_s", [](const Observation& o) { return o.state.start_s; },
          [](Observation& o, double v) { o.state.start_s = o.state.steady_from_s = v; }},
      ObservationNumberColumn{
          "end_s", [](const Observation& o) { return o.state.end_s; },
          [](Observation& o, double v) { o.state.end_s = o.state.steady_to_s = v; }},
      DRILLKIT_COLUMN("depth_ft", depth_ft),
      DRILLKIT_COLUMN("depth_from_ft", depth_from_ft),
      DRILLKIT_COLUMN("depth_to_ft", depth_to_ft),
      DRILLKIT_COLUMN(c.w, w),
      DRILLKIT_COLUMN(c.w_sd, w_sd),
      DRILLKIT_COLUMN("rpm", rpm),
      DRILLKIT_COLUMN("rpm_sd", rpm_sd),
      DRILLKIT_COLUMN("rpm_setpoint", rpm_setpoint),
      DRILLKIT_COLUMN(c.rotation, rotation),
      DRILLKIT_COLUMN(c.rotation_sd, rotation_sd),
      DRILLKIT_COLUMN(c.dist, dist),
      DRILLKIT_COLUMN(c.dist_sd, dist_sd),
      DRILLKIT_COLUMN("rate_ft_per_hr", rate_ft_per_hr),
      DRILLKIT_COLUMN("rate_sd_ft_per_hr", rate_sd_ft_per_hr),
      DRILLKIT_COLUMN("rn_in_per_rev", rn_in_per_rev),
      DRILLKIT_COLUMN("rn_sd_in_per_rev", rn_sd_in_per_rev),
      DRILLKIT_COLUMN("vibration_axial_rms_g", vibration_axial_rms_g),
      DRILLKIT_COLUMN("vibration_transverse_rms_g", vibration_transverse_rms_g),
      DRILLKIT_COLUMN("vibration_longitudinal_rms_g", vibration_longitudinal_rms_g),
      DRILLKIT_COLUMN("bailing_air_psi", bailing_air_psi),
      ObservationNumberColumn{
          "samples", [](const Observation& o) { return static_cast<double>(o.samples); },
          [](Observation& o, double v) { o.samples = std::isfinite(v) ? static_cast<int>(v) : 0; },
          true},
      DRILLKIT_COLUMN("valid_fraction", valid_fraction)};
#undef DRILLKIT_COLUMN
}

void WriteObservationsCsv(const ObservationTable& table, std::ostream& out) {
  const std::vector<ObservationNumberColumn> columns = NumberColumns(table.quantities);
  out << "log,state,test,stepped";
  for (std::size_t c = 0; c < columns.size(); ++c) {
    out << (c == kNumberColumnsBeforeRock ? ",rock," : ",") << columns[c].name;
  }
  out << '\n' << std::setprecision(10);
  std::map<std::string, int> state_of_log;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const Observation& o = table.rows[i];
    out << CsvField(table.logs[i]) << ',' << ++state_of_log[table.logs[i]] << ',' << o.state.test
        << ',' << CsvField(o.state.stepped);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      out << (c == kNumberColumnsBeforeRock ? "," + CsvField(o.rock) + "," : ",");
      const double v = columns[c].get(o);
      if (std::isfinite(v)) out << v;
    }
    out << '\n';
  }
}

ObservationTable ReadObservationsCsv(const std::string& path) {
  Csv csv(path);
  if ((csv.Has("feed_kpa") || csv.Has("wob_kn")) && !csv.Has("feed_psi") && !csv.Has("wob_klbf")) {
    csv.FromSi();
  }
  ObservationTable table;
  if (csv.Has("wob_klbf")) table.quantities.w = acquisition::Quantity::kWeightOnBit;
  if (csv.Has("torque_ft_lbf")) table.quantities.rotation = acquisition::Quantity::kTorque;
  const std::size_t log = csv.Column("log"), test = csv.Column("test"),
                    stepped = csv.Column("stepped"), rock = csv.Column("rock");
  const std::vector<ObservationNumberColumn> numbers = NumberColumns(table.quantities);
  std::vector<std::size_t> columns;
  for (const ObservationNumberColumn& n : numbers) columns.push_back(csv.Column(n.name));
  for (std::size_t r = 0; r < csv.size(); ++r) {
    Observation o;
    o.state.test = csv.Count(r, test);
    o.state.stepped = csv.Text(r, stepped);
    o.rock = csv.Text(r, rock);
    for (std::size_t c = 0; c < numbers.size(); ++c) {
      numbers[c].set(o, numbers[c].whole ? csv.Count(r, columns[c]) : csv.Number(r, columns[c]));
    }
    table.logs.push_back(csv.Text(r, log));
    table.rows.push_back(o);
  }
  return table;
}

ObservationColumnMap ReadObservationColumnMap(const std::string& path) {
  const nlohmann::json json = ReadJsonFile(path);
  const JsonNode root(json, path);
  root.CheckSchema("observation-columns", 1);
  root.ExpectOnlyKeys({"schema", "description", "w", "rpm", "rate", "rock", "rotation", "dist",
                       "depth", "test", "stepped"});
  ObservationColumnMap map;
  using acquisition::Quantity;
  const auto spec = [&](const JsonNode& node, Quantity default_quantity, Quantity& quantity,
                        std::initializer_list<Quantity> allowed) {
    node.ExpectOnlyKeys({"column", "quantity", "unit"});
    ColumnSpec c;
    c.column = node.At("column").String();
    quantity = default_quantity;
    if (const auto q = node.Find("quantity")) {
      const auto parsed = acquisition::QuantityFromName(q->String());
      bool ok = false;
      for (const Quantity a : allowed) ok = ok || (parsed && *parsed == a);
      std::string names;
      for (const Quantity a : allowed)
        names += (names.empty() ? "" : " or ") + std::string(acquisition::QuantityName(a));
      if (!ok) q->Fail("expected " + names);
      quantity = *parsed;
    }
    const std::string unit = node.Find("unit") ? node.At("unit").String()
                                               : std::string(acquisition::InternalUnit(quantity));
    const auto conversion = acquisition::ConversionToInternal(quantity, unit);
    if (!conversion) {
      node.At("unit").Fail("expected a unit of " +
                           std::string(acquisition::QuantityName(quantity)));
    }
    c.factor = conversion->factor;
    c.offset = conversion->offset;
    return c;
  };
  Quantity ignored;
  map.w = spec(root.At("w"), Quantity::kFeedPressure, map.w_quantity,
               {Quantity::kFeedPressure, Quantity::kWeightOnBit});
  map.rpm = spec(root.At("rpm"), Quantity::kRotarySpeed, ignored, {Quantity::kRotarySpeed});
  map.rate =
      spec(root.At("rate"), Quantity::kPenetrationRate, ignored, {Quantity::kPenetrationRate});
  if (const auto r = root.Find("rotation")) {
    map.rotation = spec(*r, Quantity::kRotationPressure, map.rotation_quantity,
                        {Quantity::kRotationPressure, Quantity::kTorque});
  }
  if (const auto d = root.Find("dist")) {
    map.dist =
        spec(*d, map.rotation_quantity, ignored, {Quantity::kRotationPressure, Quantity::kTorque});
  }
  if (const auto d = root.Find("depth")) {
    map.depth = spec(*d, Quantity::kHoleDepth, ignored, {Quantity::kHoleDepth});
  }
  const JsonNode rock = root.At("rock");
  if (rock.raw().is_array()) {
    rock.ForEachElement([&](const JsonNode& column) { map.rock.push_back(column.String()); });
    if (map.rock.empty()) rock.Fail("expected one column or more");
  } else {
    map.rock.push_back(rock.String());
  }
  if (const auto t = root.Find("test")) map.test = t->String();
  if (const auto s = root.Find("stepped")) map.stepped = s->String();
  return map;
}

ObservationTable ReadObservationsCsv(const std::string& path, const ObservationColumnMap& map) {
  const Csv csv(path);
  ObservationTable table;
  table.quantities = {map.w_quantity, map.rotation_quantity};
  const auto value = [&](std::size_t r, const std::optional<ColumnSpec>& spec) {
    if (!spec) return kNaN;
    return spec->factor * csv.Number(r, csv.Column(spec->column)) + spec->offset;
  };
  std::vector<std::size_t> rock_columns;
  for (const std::string& name : map.rock) rock_columns.push_back(csv.Column(name));
  for (std::size_t r = 0; r < csv.size(); ++r) {
    Observation o;
    o.state.stepped = map.stepped ? csv.Text(r, csv.Column(*map.stepped)) : "";
    if (map.test) o.state.test = csv.Count(r, csv.Column(*map.test));
    o.state.start_s = o.state.end_s = o.state.steady_from_s = o.state.steady_to_s = kNaN;
    for (std::size_t i = 0; i < rock_columns.size(); ++i)
      o.rock += (i ? "/" : "") + csv.Text(r, rock_columns[i]);
    o.w = value(r, map.w);
    o.rpm = value(r, map.rpm);
    o.rate_ft_per_hr = value(r, map.rate);
    o.rotation = value(r, map.rotation);
    o.dist = value(r, map.dist);
    o.depth_ft = o.depth_from_ft = o.depth_to_ft = value(r, map.depth);
    o.rn_in_per_rev = o.rpm >= 1.0 ? o.rate_ft_per_hr / (5.0 * o.rpm) : kNaN;
    o.w_sd = o.rpm_sd = o.rotation_sd = o.dist_sd = o.rate_sd_ft_per_hr = o.rn_sd_in_per_rev = kNaN;
    o.rpm_setpoint = o.vibration_axial_rms_g = o.vibration_transverse_rms_g =
        o.vibration_longitudinal_rms_g = o.bailing_air_psi = kNaN;
    o.samples = 1;
    o.valid_fraction = 1.0;
    table.logs.push_back(std::filesystem::path(path).filename().string());
    table.rows.push_back(o);
  }
  return table;
}

}  // namespace drillkit::regression
