#include "acquisition/channel_map.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/suggest.h"
#include "model/model_file.h"

namespace drillkit::acquisition {
namespace {

// The bounds of a map's numbers (docs/formats.md, "Limits"): a transducer's volts and a
// calibration's values and gains stay far inside what a double holds through every
// conversion.
constexpr double kMaxVolts = 1e4;
constexpr double kMaxValue = 1e9;

constexpr int kMajorVersion = 1;

double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto upper = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(upper - x.begin());
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

Calibration ReadCalibration(const JsonNode& node) {
  Calibration c;
  if (node.Has("table")) {
    node.ExpectOnlyKeys({"table"});
    const JsonNode table = node.At("table");
    table.ExpectOnlyKeys({"volts", "values"});
    c.kind = Calibration::Kind::kTable;
    table.At("volts").ForEachElement(
        [&](const JsonNode& v) { c.table_volts.push_back(v.NumberIn(-kMaxVolts, kMaxVolts)); });
    table.At("values").ForEachElement(
        [&](const JsonNode& v) { c.table_values.push_back(v.NumberIn(-kMaxValue, kMaxValue)); });
    if (c.table_volts.size() < 2) table.At("volts").Fail("expected at least two points");
    if (c.table_volts.size() != c.table_values.size()) {
      table.At("values").Fail("expected as many values as volts (" +
                              std::to_string(c.table_volts.size()) + ")");
    }
    for (std::size_t i = 1; i < c.table_volts.size(); ++i) {
      if (!(c.table_volts[i] > c.table_volts[i - 1])) {
        table.At("volts").Fail("expected strictly increasing volts", "[" + std::to_string(i) + "]");
      }
    }
  } else if (node.Has("pulses_per_rev")) {
    node.ExpectOnlyKeys({"hz_per_volt", "pulses_per_rev"});
    c.kind = Calibration::Kind::kPulse;
    c.hz_per_volt = node.At("hz_per_volt").NumberInHalfOpen(0.0, 1e6);
    c.pulses_per_rev = node.At("pulses_per_rev").NumberInHalfOpen(0.0, 1e4);
  } else {
    node.ExpectOnlyKeys({"gain", "offset"});
    c.kind = Calibration::Kind::kLinear;
    c.gain = node.At("gain").NumberIn(-kMaxValue, kMaxValue);
    if (c.gain == 0.0) node.At("gain").Fail("expected a non-zero gain");
    if (const auto v = node.Find("offset")) c.offset = v->NumberIn(-kMaxValue, kMaxValue);
  }
  return c;
}

template <class Json>
Json CalibrationToJson(const Calibration& c) {
  switch (c.kind) {
    case Calibration::Kind::kTable:
      return {{"table", {{"volts", c.table_volts}, {"values", c.table_values}}}};
    case Calibration::Kind::kPulse:
      return {{"hz_per_volt", c.hz_per_volt}, {"pulses_per_rev", c.pulses_per_rev}};
    case Calibration::Kind::kLinear:
      break;
  }
  return {{"gain", c.gain}, {"offset", c.offset}};
}

}  // namespace

double Calibration::Apply(double volts) const {
  switch (kind) {
    case Kind::kTable:
      return Interpolate(table_volts, table_values, volts);
    case Kind::kPulse:
      return 60.0 * hz_per_volt * volts / pulses_per_rev;
    case Kind::kLinear:
      break;
  }
  return gain * volts + offset;
}

double Calibration::Invert(double value) const {
  switch (kind) {
    case Kind::kTable: {
      if (table_values.front() <= table_values.back()) {
        return Interpolate(table_values, table_volts, value);
      }
      std::vector<double> values(table_values.rbegin(), table_values.rend());
      std::vector<double> volts(table_volts.rbegin(), table_volts.rend());
      return Interpolate(values, volts, value);
    }
    case Kind::kPulse:
      return value * pulses_per_rev / (60.0 * hz_per_volt);
    case Kind::kLinear:
      break;
  }
  return (value - offset) / gain;
}

const ChannelSpec* ChannelMap::Find(Quantity quantity) const {
  for (const ChannelSpec& channel : channels) {
    if (channel.quantity == quantity) return &channel;
  }
  return nullptr;
}

const ChannelSpec& ChannelMap::Require(Quantity quantity,
                                       const std::string& task,
                                       const std::string& map_file) const {
  const ChannelSpec* channel = Find(quantity);
  if (channel == nullptr) {
    throw InputError(map_file, "channels",
                     std::string("expected a ") + std::string(QuantityName(quantity)) +
                         " channel, which " + task + " needs");
  }
  return *channel;
}

ChannelMap ChannelMapFromJson(const nlohmann::json& document, const std::string& file) {
  const JsonNode root(document, file);
  root.CheckSchema("channels", kMajorVersion);
  root.ExpectOnlyKeys({"schema", "description", "sample_rate_hz", "channel_count",
                       "full_scale_volts", "sample_units", "csv", "rig", "channels"});
  ChannelMap map;
  map.description = root.StringOr("description", "");
  if (const auto v = root.Find("sample_rate_hz"))
    map.sample_rate_hz = v->NumberInHalfOpen(0.0, 1e6);
  if (const auto v = root.Find("channel_count")) {
    const auto count = v->Integer();
    if (count < 1 || count > 64) v->Fail("expected 1 to 64 channels");
    map.channel_count = static_cast<int>(count);
  }
  if (const auto v = root.Find("full_scale_volts")) {
    map.full_scale_volts = v->NumberInHalfOpen(0.0, kMaxVolts);
  }
  if (const auto v = root.Find("sample_units")) {
    map.samples_are_counts = v->Choice<bool>({{"normalized", false}, {"counts", true}});
  }
  if (const auto csv = root.Find("csv")) {
    csv->ExpectOnlyKeys({"delimiter", "header_after", "units_row", "data_after", "data_until",
                         "index_column", "index", "index_unit"});
    CsvLayout& layout = map.csv;
    if (const auto v = csv->Find("delimiter")) {
      layout.delimiter = v->Choice<char>({{",", ','}, {";", ';'}, {"\t", '\t'}});
    }
    layout.header_after = csv->StringOr("header_after", "");
    if (const auto v = csv->Find("units_row")) layout.units_row = v->Boolean();
    layout.data_after = csv->StringOr("data_after", "");
    layout.data_until = csv->StringOr("data_until", "");
    layout.index_column = csv->StringOr("index_column", layout.index_column);
    if (const auto v = csv->Find("index")) {
      layout.index = v->Choice<CsvLayout::Index>({{"seconds", CsvLayout::Index::kSeconds},
                                                  {"timestamp", CsvLayout::Index::kTimestamp},
                                                  {"depth", CsvLayout::Index::kDepth}});
    }
    layout.index_unit =
        csv->StringOr("index_unit", layout.index == CsvLayout::Index::kDepth ? "ft" : "s");
    if (layout.index == CsvLayout::Index::kDepth &&
        !ConversionToInternal(Quantity::kHoleDepth, layout.index_unit)) {
      csv->At("index_unit").Fail("expected a length unit (ft, m, in, cm, mm)");
    }
  }
  if (const auto rig = root.Find("rig")) {
    rig->ExpectOnlyKeys({"rod_length_ft", "deck_height_ft", "bit_diameter_in", "longest_insert_in",
                         "retention_pressure_psi", "initial_rods", "hydraulics"});
    if (const auto v = rig->Find("rod_length_ft")) {
      map.rig.rod_length_ft = v->NumberInHalfOpen(0.0, 200.0);
    }
    if (const auto v = rig->Find("deck_height_ft"))
      map.rig.deck_height_ft = v->NumberIn(-100.0, 100.0);
    if (const auto v = rig->Find("bit_diameter_in")) {
      map.rig.bit_diameter_in = v->NumberInHalfOpen(0.0, 60.0);
    }
    if (const auto v = rig->Find("longest_insert_in")) {
      map.rig.longest_insert_in = v->NumberInHalfOpen(0.0, 10.0);
    }
    if (const auto v = rig->Find("retention_pressure_psi")) {
      map.rig.retention_pressure_psi = v->NumberIn(0.0, 1e5);
    }
    if (const auto v = rig->Find("initial_rods")) {
      const auto rods = v->Integer();
      if (rods < 1 || rods > 100) v->Fail("expected 1 to 100 rods");
      map.rig.initial_rods = static_cast<int>(rods);
    }
    if (const auto v = rig->Find("hydraulics")) map.rig.hydraulics = model::ReadHydraulics(*v);
  }
  std::set<int> indices;
  std::set<std::string> columns;
  std::set<Quantity> quantities;
  root.At("channels").ForEachElement([&](const JsonNode& node) {
    node.ExpectOnlyKeys({"index", "column", "quantity", "name", "unit", "calibration",
                         "full_scale_volts", "minus_retention", "comment"});
    ChannelSpec channel;
    if (const auto v = node.Find("index")) {
      const auto index = v->Integer();
      if (index < 0 || index >= 64) v->Fail("expected a channel index from 0 to 63");
      channel.index = static_cast<int>(index);
      if (!indices.insert(*channel.index).second) v->Fail("channel index used twice");
    }
    if (const auto v = node.Find("column")) {
      channel.column = v->String();
      if (!columns.insert(*channel.column).second) v->Fail("column used twice");
    }
    if (channel.index.has_value() == channel.column.has_value()) {
      node.Fail("expected exactly one of index (sound files) and column (CSV)");
    }
    const JsonNode quantity = node.At("quantity");
    const auto parsed = QuantityFromName(quantity.String());
    if (!parsed) {
      quantity.Fail("unknown quantity \"" + quantity.String() +
                    "\" (expected one of: " + QuantityNames() + ")");
    }
    channel.quantity = *parsed;
    if (channel.quantity != Quantity::kUnused && channel.quantity != Quantity::kVoice &&
        !quantities.insert(channel.quantity).second) {
      quantity.Fail("quantity mapped twice");
    }
    channel.name = node.StringOr("name", std::string(QuantityName(channel.quantity)));
    channel.unit = node.StringOr("unit", std::string(InternalUnit(channel.quantity)));
    if (!ConversionToInternal(channel.quantity, channel.unit)) {
      node.At("unit").Fail("expected a unit of " + std::string(QuantityName(channel.quantity)) +
                           " (" + AcceptedUnitList(channel.quantity) + "), got \"" + channel.unit +
                           "\"" + DidYouMean(channel.unit, AcceptedUnits(channel.quantity)));
    }
    channel.comment = node.StringOr("comment", "");
    if (const auto c = node.Find("calibration")) channel.calibration = ReadCalibration(*c);
    if (channel.calibration.kind == Calibration::Kind::kPulse &&
        channel.quantity != Quantity::kRotarySpeed &&
        channel.quantity != Quantity::kRotarySpeedSetpoint) {
      node.At("calibration").Fail("expected a pulse calibration only on a rotary speed");
    }
    if (const auto v = node.Find("full_scale_volts"))
      channel.full_scale_volts = v->NumberInHalfOpen(0.0, kMaxVolts);
    if (const auto v = node.Find("minus_retention")) {
      channel.minus_retention = v->Boolean();
      if (channel.minus_retention && channel.quantity != Quantity::kFeedPressure &&
          channel.quantity != Quantity::kFeedSetpoint) {
        v->Fail("expected minus_retention only on feed_pressure or feed_setpoint");
      }
    }
    map.channels.push_back(std::move(channel));
  });
  const bool inlet = map.Find(Quantity::kRotationPressureInlet) != nullptr;
  const bool outlet = map.Find(Quantity::kRotationPressureOutlet) != nullptr;
  if (inlet != outlet) {
    root.At("channels")
        .Fail("expected both rotation_pressure_inlet and rotation_pressure_outlet, or neither");
  }
  if (inlet && map.Find(Quantity::kRotationPressure) != nullptr) {
    root.At("channels").Fail("expected rotation_pressure or the inlet/outlet pair, not both");
  }
  return map;
}

ChannelMap ReadChannelMap(const std::string& path) {
  return ChannelMapFromJson(ReadJsonFile(path), path);
}

namespace {

// The map as JSON of either kind: ordered (members as a user reads them, for files) or not.
template <class Json>
Json MapToJson(const ChannelMap& map) {
  Json out = {{"schema", "drillkit.channels/" + std::to_string(kMajorVersion)}};
  if (!map.description.empty()) out["description"] = map.description;
  if (map.sample_rate_hz) out["sample_rate_hz"] = *map.sample_rate_hz;
  if (map.channel_count) out["channel_count"] = *map.channel_count;
  out["full_scale_volts"] = map.full_scale_volts;
  out["sample_units"] = map.samples_are_counts ? "counts" : "normalized";
  {
    const CsvLayout& layout = map.csv;
    Json csv = {{"index_column", layout.index_column}, {"units_row", layout.units_row}};
    if (layout.delimiter != '\0') csv["delimiter"] = std::string(1, layout.delimiter);
    if (!layout.header_after.empty()) csv["header_after"] = layout.header_after;
    if (!layout.data_after.empty()) csv["data_after"] = layout.data_after;
    if (!layout.data_until.empty()) csv["data_until"] = layout.data_until;
    csv["index"] = layout.index == CsvLayout::Index::kSeconds     ? "seconds"
                   : layout.index == CsvLayout::Index::kTimestamp ? "timestamp"
                                                                  : "depth";
    csv["index_unit"] = layout.index_unit;
    out["csv"] = csv;
  }
  out["rig"] = {{"rod_length_ft", map.rig.rod_length_ft},
                {"deck_height_ft", map.rig.deck_height_ft},
                {"bit_diameter_in", map.rig.bit_diameter_in},
                {"longest_insert_in", map.rig.longest_insert_in},
                {"retention_pressure_psi", map.rig.retention_pressure_psi},
                {"initial_rods", map.rig.initial_rods}};
  if (map.rig.hydraulics) out["rig"]["hydraulics"] = model::HydraulicsToJson(*map.rig.hydraulics);
  Json channels = Json::array();
  for (const ChannelSpec& c : map.channels) {
    Json entry;
    if (c.index) entry["index"] = *c.index;
    if (c.column) entry["column"] = *c.column;
    entry["quantity"] = QuantityName(c.quantity);
    entry["name"] = c.name;
    entry["unit"] = c.unit;
    if (!c.comment.empty()) entry["comment"] = c.comment;
    entry["calibration"] = CalibrationToJson<Json>(c.calibration);
    if (c.full_scale_volts) entry["full_scale_volts"] = *c.full_scale_volts;
    if (c.minus_retention) entry["minus_retention"] = true;
    channels.push_back(entry);
  }
  out["channels"] = channels;
  return out;
}

}  // namespace

nlohmann::json ChannelMapToJson(const ChannelMap& map) {
  return MapToJson<nlohmann::json>(map);
}

std::string ChannelMapText(const ChannelMap& map) {
  return MapToJson<nlohmann::ordered_json>(map).dump(2) + "\n";
}

void WriteChannelMap(const std::string& path, const ChannelMap& map) {
  const std::string text = ChannelMapText(map);
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

std::string ResolveChannelMap(const std::string& recording_path, const std::string& given) {
  std::error_code error;
  if (!std::filesystem::exists(recording_path, error)) {
    throw InputError(recording_path, "", "no such file");
  }
  if (!given.empty()) return given;
  const std::string sidecar = SidecarMapPath(recording_path);
  if (!std::filesystem::exists(sidecar, error)) {
    throw InputError(
        recording_path, "",
        "expected a channel map: pass --channels MAP or put " + sidecar +
            " beside the recording, or draft one from the file with \"drillkit map draft " +
            recording_path + " -o MAP\" (docs/formats.md, \"Channel map\")");
  }
  return sidecar;
}

std::string SidecarMapPath(const std::string& recording_path) {
  std::filesystem::path path(recording_path);
  path.replace_extension(".channels.json");
  return path.string();
}

}  // namespace drillkit::acquisition
