#include "acquisition/survey.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <deque>
#include <fstream>
#include <set>
#include <sstream>

#include "acquisition/number_text.h"
#include "acquisition/sources.h"
#include "acquisition/timestamp.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/number_format.h"

namespace drillkit::acquisition {
namespace {

constexpr std::size_t kLinesForLayout = 400;
constexpr std::size_t kRowsForIndex = 200;
constexpr std::size_t kFramesPerRead = 4096;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A name as compared with the spellings below: its letters and digits, lower case.
std::string Key(std::string_view name) {
  std::string key;
  for (const char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return key;
}

bool SameLetters(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

constexpr std::array<Quantity, 18> kAllQuantities = {Quantity::kFeedPressure,
                                                     Quantity::kRotationPressure,
                                                     Quantity::kRotationPressureInlet,
                                                     Quantity::kRotationPressureOutlet,
                                                     Quantity::kRotarySpeed,
                                                     Quantity::kHeadPosition,
                                                     Quantity::kRotarySpeedSetpoint,
                                                     Quantity::kFeedSetpoint,
                                                     Quantity::kVibrationAxial,
                                                     Quantity::kVibrationTransverse,
                                                     Quantity::kVibrationLongitudinal,
                                                     Quantity::kBailingAirPressure,
                                                     Quantity::kWeightOnBit,
                                                     Quantity::kTorque,
                                                     Quantity::kPenetrationRate,
                                                     Quantity::kHoleDepth,
                                                     Quantity::kBitDepth,
                                                     Quantity::kVoice};

// Units loggers write that drillkit does not convert, so that a header's last word is still
// known as a unit ("Mud Flow In L/min", "USROP Gamma gAPI").
constexpr std::array<std::string_view, 27> kOtherUnits = {
    "%",   "s",     "ms",    "min",      "h",    "gAPI", "API",   "L/min", "gal/min",
    "gpm", "g/cm3", "kg/m3", "ppg",      "degC", "degF", "deg",   "dega",  "kg",
    "kgf", "N",     "ppm",   "unitless", "1/s",  "m3",   "ohm.m", "us/ft", "-"};

// Spellings of accepted units that differ by more than letter case.
constexpr std::array<std::pair<std::string_view, std::string_view>, 13> kUnitAliases = {{
    {"kNm", "kN.m"},
    {"kN-m", "kN.m"},
    {"Nm", "N.m"},
    {"N-m", "N.m"},
    {"klb", "klbf"},
    {"kip", "klbf"},
    {"lb", "lbf"},
    {"f", "ft"},
    {"feet", "ft"},
    {"1/min", "rpm"},
    {"r/min", "rpm"},
    {"psig", "psi"},
    {"psia", "psi"},
}};

bool IsKnownUnit(std::string_view word) {
  if (word.empty()) return false;
  for (const Quantity q : kAllQuantities) {
    if (AcceptedSpelling(q, word)) return true;
  }
  for (const auto& [alias, unit] : kUnitAliases) {
    if (SameLetters(alias, word)) return true;
  }
  return std::any_of(kOtherUnits.begin(), kOtherUnits.end(),
                     [&](std::string_view unit) { return SameLetters(unit, word); });
}

// The unit a map accepts for `quantity` that `unit` spells, directly, in other case or by a
// common alias.
std::optional<std::string> MapUnit(Quantity quantity, std::string_view unit) {
  if (const auto spelled = AcceptedSpelling(quantity, unit)) return spelled;
  for (const auto& [alias, accepted] : kUnitAliases) {
    if (SameLetters(alias, unit)) return AcceptedSpelling(quantity, accepted);
  }
  return std::nullopt;
}

struct NameAndUnit {
  std::string name;
  std::string unit;
};

// The unit a header cell carries: "Torque (kN.m)", "Torque [kN.m]", "Torque kN.m", "feed_psi".
NameAndUnit SplitHeaderUnit(const std::string& cell) {
  const std::string_view text = cell;
  if (text.size() > 2 && (text.back() == ')' || text.back() == ']')) {
    const std::size_t open = text.rfind(text.back() == ')' ? '(' : '[');
    if (open != std::string_view::npos && open > 0) {
      const std::string_view unit = TrimCell(text.substr(open + 1, text.size() - open - 2));
      if (IsKnownUnit(unit)) {
        return {std::string(TrimCell(text.substr(0, open))), std::string(unit)};
      }
    }
  }
  for (const char separator : {' ', '_'}) {
    const std::size_t at = text.rfind(separator);
    if (at == std::string_view::npos || at == 0) continue;
    const std::string_view word = text.substr(at + 1);
    if (IsKnownUnit(word) && word != "-") {
      return {std::string(TrimCell(text.substr(0, at))), std::string(word)};
    }
  }
  return {cell, ""};
}

bool IsTimeName(const std::string& key) {
  static const std::set<std::string> names = {"time",        "times",    "timestamp", "datum",
                                              "date",        "datetime", "t",         "elapsed",
                                              "elapsedtime", "timesec",  "clock"};
  return names.count(key) > 0 || key.rfind("time", 0) == 0;
}

bool IsDepthName(const std::string& key) {
  static const std::set<std::string> names = {"depth",     "dept",          "md",
                                              "holedepth", "measureddepth", "bitdepth",
                                              "bitdep",    "totaldepth",    "depthmd"};
  return names.count(key) > 0;
}

// How a column's name says what it measures. A name equal to one of `exact` scores 3, one
// holding one of `contains` 2, and 1 when it also holds one of `weak` (taken only where no
// better name is there); one holding any of `exclude` never matches.
struct NameRule {
  Quantity quantity;
  std::vector<std::string_view> exact;
  std::vector<std::string_view> contains;
  std::vector<std::string_view> exclude;
  std::vector<std::string_view> weak = {};
};

const std::vector<NameRule>& NameRules() {
  static const std::vector<NameRule> rules = {
      {Quantity::kRotarySpeedSetpoint,
       {},
       {"rpmsetpoint", "speedsetpoint", "rpmref", "rpmcommand", "speedref"},
       {}},
      {Quantity::kFeedSetpoint, {}, {"feedsetpoint", "feedref", "pulldownsetpoint"}, {}},
      {Quantity::kWeightOnBit,
       {"wob", "swob", "wobavg", "bitweight", "weightonbit"},
       {"weightonbit", "bitweight"},
       {}},
      {Quantity::kTorque, {"tq", "tor", "trq", "torq", "tqa", "stor", "torque"}, {"torque"}, {}},
      {Quantity::kRotationPressure,
       {"rp", "rotp", "rotpress"},
       {"rotationpressure", "rotarypressure", "rotationpress", "rotarypress"},
       {}},
      {Quantity::kRotarySpeed,
       {"rpm", "rsp", "rpma", "surfrpm", "bitrpm", "rotaryspeed", "rotationspeed", "rotspeed",
        "rotationtool"},
       {"rotaryspeed", "rotationspeed", "rotationalspeed", "rotspeed", "rpm"},
       {"tach", "setpoint", "ref", "pump", "stroke"},
       {"shaft", "engine", "motor"}},
      {Quantity::kPenetrationRate,
       {"rop", "as", "ropa", "ropavg", "ropi", "rateofpenetration", "penetrationrate",
        "advancespeed", "penetration"},
       {"rateofpenetration", "penetrationrate", "advancespeed"},
       {}},
      {Quantity::kHoleDepth,
       {"depth", "dept", "md", "holedepth", "measureddepth", "totaldepth", "depthmd"},
       {"holedepth", "measureddepth", "depth"},
       {"stop", "offset", "bit"}},
      {Quantity::kBitDepth,
       {"bitdepth", "dbtm", "bitpos", "bitposition", "bdep"},
       {"bitdepth", "bitposition", "depthbit"},
       {"stop", "offset"}},
      {Quantity::kFeedPressure,
       {"fp", "tp", "pd", "feed", "pulldown", "thrust", "crowd"},
       {"pulldown", "feedpressure", "thrust", "crowd", "feed"},
       {"setpoint", "ref", "flow", "rate"}},
      {Quantity::kBailingAirPressure,
       {"spp", "sppa", "air", "ip", "bap", "airpressure", "flushpressure"},
       {"standpipe", "bailing", "airpressure", "flush", "injectionpressure"},
       {"flow", "rate"}},
      {Quantity::kHeadPosition,
       {"head", "headpos", "hpos", "headposition"},
       {"headposition", "headpos"},
       {}},
      {Quantity::kVibrationAxial, {}, {"axialvib", "vibaxial", "vibrationaxial"}, {}},
      {Quantity::kVibrationTransverse,
       {},
       {"transversevib", "vibtransverse", "vibrationtransverse", "lateralvib"},
       {}},
  };
  return rules;
}

struct NameMatch {
  Quantity quantity = Quantity::kUnused;
  int score = 0;
  std::string spelling;
};

NameMatch MatchName(const std::string& key) {
  NameMatch best;
  const auto holds = [&](std::string_view part) { return key.find(part) != std::string::npos; };
  for (const NameRule& rule : NameRules()) {
    if (std::any_of(rule.exclude.begin(), rule.exclude.end(), holds)) continue;
    int score = 0;
    std::string spelling;
    if (std::find(rule.exact.begin(), rule.exact.end(), key) != rule.exact.end()) {
      score = 3;
      spelling = key;
    } else {
      for (const std::string_view part : rule.contains) {
        if (holds(part)) {
          score = 2;
          spelling = std::string(part);
          break;
        }
      }
    }
    if (score > 0 && std::any_of(rule.weak.begin(), rule.weak.end(), holds)) score = 1;
    if (score > best.score) best = {rule.quantity, score, spelling};
  }
  return best;
}

// A bit bigger than drillkit's rig limit is not a bit size.
constexpr double kMaxBitDiameterIn = 60.0;

// The guess for one named column: its quantity from the name, checked against its unit.
void GuessColumn(ColumnSurvey& column, int& score) {
  score = 0;
  const std::string key = Key(SplitHeaderUnit(column.name).name);
  if (column.numbers == 0) {
    column.why = column.text > 0 ? "holds text, not numbers (\"" + column.first_text + "\")"
                                 : "holds no values";
    return;
  }
  if (column.text > 0) {
    column.why = std::to_string(column.text) + " cells hold text (first \"" + column.first_text +
                 "\"), which the reader would refuse";
    return;
  }
  const NameMatch match = MatchName(key);
  if (match.quantity == Quantity::kUnused) {
    column.why = key.find("bitdep") != std::string::npos
                     ? "a bit depth: drillkit does not take a bit-depth channel yet; map a hole "
                       "depth or the head position"
                     : "no drillkit quantity is named like it";
    return;
  }
  Quantity quantity = match.quantity;
  std::string why =
      std::string(match.score == 3 ? "named \"" : "its name holds \"") + match.spelling + "\"";
  const std::string& unit = column.unit;
  const auto as = [&](Quantity other) { return MapUnit(other, unit); };
  std::optional<std::string> map_unit;
  if (unit.empty()) {
    map_unit = std::string(InternalUnit(quantity));
    why += "; the file gives no unit: read as " + *map_unit + ", check it";
  } else if ((map_unit = as(quantity))) {
    why += ", in " + unit;
  } else if (quantity == Quantity::kTorque && (map_unit = as(Quantity::kRotationPressure))) {
    quantity = Quantity::kRotationPressure;
    why += ", in " + unit + ": a torque recorded as a pressure is the rotation pressure";
  } else if (quantity == Quantity::kWeightOnBit && (map_unit = as(Quantity::kFeedPressure))) {
    quantity = Quantity::kFeedPressure;
    why += ", in " + unit + ": a weight recorded as a pressure is the feed pressure";
  } else if (quantity == Quantity::kFeedPressure && (map_unit = as(Quantity::kWeightOnBit))) {
    quantity = Quantity::kWeightOnBit;
    why += ", in " + unit + ": a feed recorded as a force is the weight on bit";
  } else if (unit == "%" &&
             (quantity == Quantity::kTorque || quantity == Quantity::kRotationPressure ||
              quantity == Quantity::kFeedPressure)) {
    quantity =
        quantity == Quantity::kFeedPressure ? Quantity::kFeedPressure : Quantity::kRotationPressure;
    map_unit = "psi";
    why +=
        ", in % of the rig's maximum: read as psi with gain 1 (a placeholder); set "
        "calibration.gain to the full-scale pressure in psi / 100";
  } else {
    column.why = "named like " + std::string(QuantityName(quantity)) + " (\"" + match.spelling +
                 "\") but in \"" + unit + "\", not one of its units (" +
                 AcceptedUnitList(quantity) + ")";
    return;
  }
  if ((quantity == Quantity::kHoleDepth || quantity == Quantity::kBitDepth) && column.low < 0.0 &&
      column.high <= 0.05 * std::abs(column.low)) {
    column.gain = -1.0;
    why += "; runs negative downward (" + Significant(column.low) + " to " +
           Significant(column.high) + "): calibration gain -1";
  }
  column.guess = quantity;
  column.map_unit = *map_unit;
  column.why = why;
  score = match.score;
}

// Each quantity goes to the column whose name says it best (the first of equals); the
// others are left unused and say which column was chosen.
void GuessQuantities(FileSurvey& survey) {
  std::vector<int> scores(survey.columns.size(), 0);
  for (std::size_t i = 0; i < survey.columns.size(); ++i) GuessColumn(survey.columns[i], scores[i]);
  for (std::size_t i = 0; i < survey.columns.size(); ++i) {
    ColumnSurvey& column = survey.columns[i];
    if (column.guess == Quantity::kUnused) continue;
    for (std::size_t j = 0; j < survey.columns.size(); ++j) {
      const ColumnSurvey& other = survey.columns[j];
      if (j == i || other.guess != column.guess) continue;
      if (scores[j] > scores[i] || (scores[j] == scores[i] && j < i)) {
        column.why = "also named like " + std::string(QuantityName(column.guess)) + "; \"" +
                     other.name + "\" was chosen (" + other.why + ")";
        column.guess = Quantity::kUnused;
        column.map_unit.clear();
        column.gain = 1.0;
        break;
      }
    }
  }
  for (ColumnSurvey& column : survey.columns) {
    const std::string key = Key(SplitHeaderUnit(column.name).name);
    const bool bit_size = key.find("diameter") != std::string::npos ||
                          key.find("bitsize") != std::string::npos || key == "augerod";
    const auto length_unit = MapUnit(Quantity::kHoleDepth, column.unit);
    if (!bit_size || !length_unit || column.numbers == 0 || column.text > 0) continue;
    const double inches_per_unit =
        12.0 * ConversionToInternal(Quantity::kHoleDepth, *length_unit)->factor;
    if (column.low != column.high) {
      survey.notes.push_back("\"" + column.name + "\" (a bit size) varies from " +
                             Significant(column.low) + " to " + Significant(column.high) + " " +
                             column.unit + ": rig.bit_diameter_in is left at its default");
    } else if (column.low * inches_per_unit > 0.0 &&
               column.low * inches_per_unit <= kMaxBitDiameterIn) {
      survey.bit_diameter_in = column.low * inches_per_unit;
      column.why = "the bit size: the map's rig.bit_diameter_in is " +
                   Significant(*survey.bit_diameter_in) + " in";
    }
    break;
  }
}

struct Line {
  std::size_t number = 0;
  std::string text;
};

bool IsMarker(std::string_view text) {
  return text.size() >= 3 && text.front() == '[' && text.back() == ']' &&
         text.find_first_of(",;\t") == std::string_view::npos;
}

bool HoldsData(std::string_view marker) {
  std::string upper(marker);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper.find("DATA") != std::string::npos;
}

// The text log's rows: its first lines held for finding the layout, then the rest streamed.
class LineSource {
 public:
  explicit LineSource(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path, "", "cannot open the file for reading");
    Line line;
    while (held_.size() < kLinesForLayout && Read(line)) held_.push_back(std::move(line));
  }
  const std::vector<Line>& held() const { return held_; }
  // The lines after held()[from], held first; false at the end.
  bool Next(Line& line) {
    if (next_held_ < held_.size()) {
      line = held_[next_held_++];
      return true;
    }
    return Read(line);
  }
  void StartAfter(std::size_t held_index) { next_held_ = held_index + 1; }

 private:
  bool Read(Line& line) {
    if (!ReadBoundedLine(in_, line.text, path_, number_ + 1)) return false;
    line.number = ++number_;
    StripByteOrderMark(line.text);
    line.text = std::string(TrimCell(line.text));
    return true;
  }

  std::string path_;
  std::ifstream in_;
  std::size_t number_ = 0;
  std::vector<Line> held_;
  std::size_t next_held_ = 0;
};

struct IndexChoice {
  std::optional<std::size_t> column;
  CsvLayout::Index kind = CsvLayout::Index::kSeconds;
};

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

std::vector<double> Steps(const std::vector<double>& index) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < index.size(); ++i) {
    if (std::isfinite(index[i]) && std::isfinite(index[i - 1])) {
      steps.push_back(index[i] - index[i - 1]);
    }
  }
  return steps;
}

// A time column whose rows are mostly evenly spaced is the index; a depth column that never
// decreases is taken where the times are uneven (a depth-driven logger) or there are none.
IndexChoice ChooseIndex(const std::vector<std::string>& header,
                        const std::deque<std::vector<std::string>>& rows,
                        char delimiter) {
  std::optional<std::size_t> time_column, depth_column;
  CsvLayout::Index time_kind = CsvLayout::Index::kSeconds;
  bool even = false;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string key = Key(SplitHeaderUnit(header[c]).name);
    if (!time_column && IsTimeName(key)) {
      std::vector<double> values;
      bool numbers = true, stamps = true;
      for (const auto& row : rows) {
        const auto number = ParseCell(row[c], delimiter);
        const auto stamp = ParseTimestamp(row[c]);
        numbers = numbers && number && std::isfinite(*number);
        stamps = stamps && stamp.has_value();
        values.push_back(number && std::isfinite(*number) ? *number : stamp.value_or(kNaN));
      }
      if (rows.size() < 2 || !(numbers || stamps)) continue;
      time_column = c;
      time_kind = numbers ? CsvLayout::Index::kSeconds : CsvLayout::Index::kTimestamp;
      const std::vector<double> steps = Steps(values);
      const double median = Median(steps);
      const auto near = std::count_if(steps.begin(), steps.end(), [&](double step) {
        return step >= 0.5 * median && step <= 2.0 * median;
      });
      even = median > 0.0 && static_cast<double>(near) >= 0.8 * static_cast<double>(steps.size());
    }
    if (!depth_column && IsDepthName(key)) {
      double previous = -std::numeric_limits<double>::infinity();
      bool rising = rows.size() >= 2;
      for (const auto& row : rows) {
        const auto value = ParseCell(row[c], delimiter);
        if (!value || !std::isfinite(*value) || *value < previous) {
          rising = false;
          break;
        }
        previous = *value;
      }
      if (rising) depth_column = c;
    }
  }
  if (time_column && (even || !depth_column)) return {time_column, time_kind};
  if (depth_column) return {depth_column, CsvLayout::Index::kDepth};
  return {};
}

void SurveyText(FileSurvey& survey) {
  const std::string& path = survey.path;
  LineSource lines(path);
  const std::vector<Line>& held = lines.held();
  const auto blank = [&](std::size_t i) { return held[i].text.empty(); };
  CsvLayout& layout = survey.layout;
  std::optional<std::size_t> data_marker;
  for (std::size_t i = 0; i < held.size() && !data_marker; ++i) {
    if (IsMarker(held[i].text) && HoldsData(held[i].text)) data_marker = i;
  }
  std::optional<std::size_t> header;
  std::optional<std::size_t> section;  // the marker the header follows
  std::vector<std::string> sections;
  for (const Line& line : held) {
    if (IsMarker(line.text)) sections.push_back(AsUtf8(line.text));
  }
  if (data_marker) {
    for (std::size_t i = *data_marker; i-- > 0;) {
      if (IsMarker(held[i].text)) {
        section = i;
        break;
      }
    }
    const std::size_t from = section ? *section + 1 : 0;
    for (std::size_t i = from; i < *data_marker && !header; ++i) {
      if (!blank(i)) header = i;
    }
    if (!header) {  // the header follows the data marker
      section = data_marker;
      for (std::size_t i = *data_marker + 1; i < held.size() && !header; ++i) {
        if (!blank(i)) header = i;
      }
    }
  } else {
    // The first line with a delimiter whose next line has as many cells.
    for (std::size_t i = 0; i < held.size() && !header; ++i) {
      if (blank(i) || held[i].text.find_first_of(",;\t") == std::string::npos) continue;
      const char delimiter = DetectDelimiter(held[i].text);
      const std::size_t width = SplitRow(held[i].text, delimiter).size();
      std::size_t j = i + 1;
      while (j < held.size() && blank(j)) ++j;
      if (j == held.size() || SplitRow(held[j].text, delimiter).size() == width) header = i;
    }
    if (header) {
      for (std::size_t i = *header; i-- > 0;) {
        if (!blank(i)) {
          section = i;
          break;
        }
      }
    }
  }
  if (!header) {
    throw InputError(path, "line 1",
                     "expected a delimited text log: no line with ',', ';' or tab separated "
                     "cells followed by rows of as many");
  }
  if (section) {
    layout.header_after = AsUtf8(held[*section].text);
    const bool first =
        std::none_of(held.begin(), held.begin() + static_cast<long>(*section),
                     [&](const Line& l) { return AsUtf8(l.text) == layout.header_after; });
    if (!first) {
      survey.notes.push_back("the line before the header (\"" + layout.header_after +
                             "\") also comes earlier: the reader takes the first");
    }
  }
  if (data_marker && *data_marker > *header) layout.data_after = AsUtf8(held[*data_marker].text);
  layout.delimiter = DetectDelimiter(held[*header].text);
  const char delimiter = layout.delimiter;
  const std::vector<std::string> names = SplitRow(AsUtf8(held[*header].text), delimiter);
  std::vector<std::string> units(names.size());
  std::vector<std::string> unit_from(names.size());
  std::size_t last_layout_line = *header;
  {
    std::size_t next = *header + 1;
    while (next < held.size() && blank(next)) ++next;
    if (next < held.size() && !IsMarker(held[next].text)) {
      const std::vector<std::string> cells = SplitRow(held[next].text, delimiter);
      const auto numbers = std::count_if(cells.begin(), cells.end(), [&](const std::string& c) {
        const auto value = ParseCell(c, delimiter);
        return value && std::isfinite(*value);
      });
      if (cells.size() == names.size() && 2 * static_cast<std::size_t>(numbers) < cells.size() &&
          !ParseTimestamp(cells[0])) {
        layout.units_row = true;
        last_layout_line = next;
        for (std::size_t c = 0; c < cells.size(); ++c) {
          units[c] = IsMissingValue(cells[c]) && cells[c] != "-" ? "" : AsUtf8(cells[c]);
          unit_from[c] = units[c].empty() ? "" : "units row";
        }
      }
    }
  }
  if (!layout.units_row) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      units[c] = SplitHeaderUnit(names[c]).unit;
      unit_from[c] = units[c].empty() ? "" : "header";
    }
  }
  lines.StartAfter(layout.data_after.empty() ? last_layout_line : *data_marker);

  // Rows: the first ones held to choose the index, then all of them tallied.
  std::deque<std::vector<std::string>> pending;
  std::deque<std::size_t> pending_lines;
  std::int64_t ragged = 0;
  std::size_t first_ragged = 0;
  bool ended = false;
  const auto next_row = [&](std::vector<std::string>& cells, std::size_t& number) {
    Line line;
    while (!ended && lines.Next(line)) {
      if (line.text.empty()) continue;
      if (IsMarker(line.text) && !layout.data_after.empty()) {
        layout.data_until = AsUtf8(line.text);
        ended = true;
        break;
      }
      cells = SplitRow(line.text, delimiter);
      if (cells.size() != names.size()) {
        if (ragged++ == 0) first_ragged = line.number;
        continue;
      }
      number = line.number;
      return true;
    }
    ended = true;
    return false;
  };
  {
    std::vector<std::string> cells;
    std::size_t number = 0;
    while (pending.size() < kRowsForIndex && next_row(cells, number)) {
      pending.push_back(cells);
      pending_lines.push_back(number);
    }
  }
  const IndexChoice index = ChooseIndex(names, pending, delimiter);
  survey.has_index = index.column.has_value();
  if (index.column) {
    const std::size_t c = *index.column;
    layout.index_column = names[c];
    layout.index = index.kind;
    survey.depth_indexed = index.kind == CsvLayout::Index::kDepth;
    survey.index_name = names[c];
    if (survey.depth_indexed) {
      const auto length = MapUnit(Quantity::kHoleDepth, units[c]);
      layout.index_unit = length.value_or("ft");
      if (!length) {
        survey.notes.push_back("the depth index \"" + names[c] + "\" has " +
                               (units[c].empty() ? "no unit" : "unit \"" + units[c] + "\"") +
                               ": read as ft, check it");
      }
    } else {
      layout.index_unit = "s";
    }
    survey.index_unit = layout.index_unit;
  } else {
    survey.notes.push_back(
        "no time or depth column: the rows are a table, not a log (an observation table is "
        "read by fit --observations with --columns)");
  }
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (index.column && c == *index.column) continue;
    ColumnSurvey column;
    column.name = names[c];
    column.unit = units[c];
    column.unit_from = unit_from[c];
    survey.columns.push_back(std::move(column));
  }
  std::vector<double> first_indexes;
  double previous = kNaN;
  std::int64_t backwards = 0;
  std::size_t first_backwards = 0;
  std::vector<std::string> cells;
  std::size_t number = 0;
  while (true) {
    if (!pending.empty()) {
      cells = std::move(pending.front());
      number = pending_lines.front();
      pending.pop_front();
      pending_lines.pop_front();
    } else if (!next_row(cells, number)) {
      break;
    }
    ++survey.rows;
    std::size_t k = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (index.column && c == *index.column) {
        const auto value = index.kind == CsvLayout::Index::kTimestamp
                               ? ParseTimestamp(cells[c])
                               : ParseCell(cells[c], delimiter);
        const double at = value.value_or(kNaN);
        if (survey.rows == 1) survey.first_index = at;
        if (std::isfinite(at)) survey.last_index = at;
        if (first_indexes.size() < kRowsForIndex) first_indexes.push_back(at);
        const bool time = index.kind != CsvLayout::Index::kDepth;
        if (!std::isfinite(at) || (time && !(at > previous) && std::isfinite(previous))) {
          if (backwards++ == 0) first_backwards = number;
        }
        if (std::isfinite(at)) previous = at;
        continue;
      }
      ColumnSurvey& column = survey.columns[k++];
      const auto value = ParseCell(cells[c], delimiter);
      if (!value) {
        if (column.text++ == 0) column.first_text = AsUtf8(cells[c]);
      } else {
        column.Add(*value);
      }
    }
  }
  if (index.column) {
    survey.median_step = Median(Steps(first_indexes));
    if (!survey.depth_indexed) {
      survey.last_index -= survey.first_index;
      survey.first_index = 0.0;
      if (survey.median_step > 0.0) survey.sample_rate_hz = 1.0 / survey.median_step;
      if (backwards > 0) {
        survey.notes.push_back("time does not increase on " + std::to_string(backwards) +
                               " rows, the first at line " + std::to_string(first_backwards) +
                               ": a time-indexed reader refuses them");
      }
    } else if (backwards > 0) {
      survey.notes.push_back(std::to_string(backwards) + " rows have no depth, the first at line " +
                             std::to_string(first_backwards));
    }
  }
  if (ragged > 0) {
    survey.notes.push_back(std::to_string(ragged) + " rows have another number of cells than the " +
                           std::to_string(names.size()) + " of the header, the first at line " +
                           std::to_string(first_ragged) +
                           ": they are skipped here, refused by "
                           "the reader");
  }
  std::string format = std::string("delimited text, '") +
                       (delimiter == '\t' ? "\\t" : std::string(1, delimiter)) + "' separated";
  if (!layout.data_until.empty() &&
      std::find(sections.begin(), sections.end(), layout.data_until) == sections.end()) {
    sections.push_back(layout.data_until);
  }
  if (!sections.empty()) {
    format += ", sections";
    for (const std::string& s : sections) format += " " + s;
  }
  if (layout.units_row) format += ", a units row";
  survey.format = format;
}

void TallyFrames(FileSurvey& survey, SampleSource& source) {
  std::vector<double> values, index, first_indexes;
  const std::size_t width = survey.columns.size();
  bool first = true;
  while (source.Read(kFramesPerRead, values, index) > 0) {
    for (std::size_t k = 0; k < index.size(); ++k) {
      if (first) survey.first_index = index[k];
      first = false;
      survey.last_index = index[k];
      if (first_indexes.size() < kRowsForIndex) first_indexes.push_back(index[k]);
      for (std::size_t c = 0; c < width; ++c) survey.columns[c].Add(values[k * width + c]);
    }
    survey.rows += static_cast<std::int64_t>(index.size());
  }
  survey.median_step = Median(Steps(first_indexes));
}

// A source whose columns carry names and units (LAS curves, DIGGS properties), every one read.
void SurveyNamedColumns(FileSurvey& survey, SampleSource& source, const char* unit_from) {
  const SourceInfo& info = source.info();
  survey.format = info.format;
  survey.has_index = true;
  survey.depth_indexed = info.depth_indexed;
  survey.index_name = info.index_name;
  survey.index_unit = info.depth_indexed ? "ft" : "s";
  for (std::size_t c = 0; c < info.column_names.size(); ++c) {
    ColumnSurvey column;
    column.name = info.column_names[c];
    column.unit = info.column_units[c];
    column.unit_from = column.unit.empty() ? "" : unit_from;
    survey.columns.push_back(std::move(column));
  }
  TallyFrames(survey, source);
}

void SurveyLas(FileSurvey& survey) {
  const SourceInfo names = OpenLas(survey.path, {})->info();
  const auto source = OpenLas(survey.path, names.column_names, true);
  const SourceInfo& info = source->info();
  SurveyNamedColumns(survey, *source, "~C");
  for (std::size_t c = 0; c < survey.columns.size(); ++c) {
    ColumnSurvey& column = survey.columns[c];
    column.text = source->text_cells()[c];
    column.missing -= column.text;  // read as NaN, counted as text instead
    column.first_text = source->first_texts()[c];
  }
  survey.notes.insert(survey.notes.end(), source->warnings().begin(), source->warnings().end());
  if (!info.depth_indexed) {
    survey.sample_rate_hz = info.sample_rate_hz > 0.0  ? info.sample_rate_hz
                            : survey.median_step > 0.0 ? 1.0 / survey.median_step
                                                       : 0.0;
  }
}

void SurveyDiggs(FileSurvey& survey) {
  const SourceInfo names = OpenDiggs(survey.path, {}, std::nullopt)->info();
  const auto source = OpenDiggs(survey.path, names.column_names, std::nullopt, true);
  SurveyNamedColumns(survey, *source, "uom");
  if (survey.median_step > 0.0) survey.sample_rate_hz = 1.0 / survey.median_step;
}

void SurveySound(FileSurvey& survey) {
  const auto source = OpenSoundFile(survey.path, false);
  const SourceInfo& info = source->info();
  survey.format = info.format;
  survey.has_index = true;
  survey.index_name = "time";
  survey.index_unit = "s";
  survey.sample_rate_hz = info.sample_rate_hz;
  for (int c = 0; c < info.channels; ++c) {
    ColumnSurvey column;
    column.name = "channel " + std::to_string(c);
    column.channel = c;
    column.unit = "normalized";
    column.unit_from = "sound file";
    column.why =
        "a sound file names no channels: set its quantity, unit and calibration from "
        "the rig's wiring (docs/formats.md, \"Channel map\")";
    survey.columns.push_back(std::move(column));
  }
  TallyFrames(survey, *source);
}

}  // namespace

void ColumnSurvey::Add(double value) {
  if (!std::isfinite(value)) {
    ++missing;
    return;
  }
  ++numbers;
  low = std::min(low, value);
  high = std::max(high, value);
  sum += value;
}

double ColumnSurvey::MissingShare() const {
  const std::int64_t cells = numbers + missing + text;
  return cells > 0 ? static_cast<double>(missing) / static_cast<double>(cells) : 0.0;
}

FileSurvey SurveyRecording(const std::string& path) {
  FileSurvey survey;
  survey.path = path;
  if (IsDiggs(path)) {
    survey.kind = FileSurvey::Kind::kDiggs;
    SurveyDiggs(survey);
  } else if (IsLas(path)) {
    survey.kind = FileSurvey::Kind::kLas;
    SurveyLas(survey);
  } else if (IsTextExport(path)) {
    survey.kind = FileSurvey::Kind::kText;
    SurveyText(survey);
  } else {
    survey.kind = FileSurvey::Kind::kSound;
    SurveySound(survey);
  }
  if (survey.kind != FileSurvey::Kind::kSound) GuessQuantities(survey);
  return survey;
}

ChannelMap DraftChannelMap(const FileSurvey& survey) {
  if (!survey.has_index) {
    throw InputError(survey.path, "",
                     "expected a log with a time or depth column to draft a channel map for; "
                     "its rows are a table (an observation table is read by fit --observations "
                     "with --columns)");
  }
  ChannelMap map;
  std::vector<std::string> mapped, unmapped;
  if (survey.kind == FileSurvey::Kind::kSound) {
    map.sample_rate_hz = survey.sample_rate_hz;
    map.channel_count = static_cast<int>(survey.columns.size());
  } else {
    map.csv = survey.layout;
  }
  if (survey.bit_diameter_in) map.rig.bit_diameter_in = *survey.bit_diameter_in;
  std::set<std::string> columns;
  for (const ColumnSurvey& column : survey.columns) {
    if (!column.channel && (column.name.empty() || !columns.insert(column.name).second)) {
      unmapped.push_back("\"" + column.name + "\" (" +
                         (column.name.empty() ? "no name"
                                              : "named twice: the reader finds the "
                                                "first") +
                         ")");
      continue;
    }
    ChannelSpec channel;
    channel.index = column.channel;
    if (!column.channel) channel.column = column.name;
    channel.quantity = column.guess;
    channel.comment = column.why;
    if (column.guess == Quantity::kUnused) {
      channel.name = column.name;
      unmapped.push_back("\"" + column.name + "\"");
    } else {
      channel.name = std::string(QuantityName(column.guess));
      channel.unit = column.map_unit;
      channel.calibration.gain = column.gain;
      mapped.push_back(channel.name + " from \"" + column.name + "\"");
    }
    map.channels.push_back(std::move(channel));
  }
  std::string description = "Drafted by drillkit map draft from " + AsUtf8(survey.path) + " (" +
                            survey.format + "), indexed by " +
                            (survey.index_name.empty() ? "time" : "\"" + survey.index_name + "\"");
  description += mapped.empty() ? ". Nothing mapped" : ". Mapped: ";
  for (std::size_t i = 0; i < mapped.size(); ++i) description += (i ? ", " : "") + mapped[i];
  if (!unmapped.empty()) {
    description += ". Left unmapped: ";
    for (std::size_t i = 0; i < unmapped.size(); ++i) description += (i ? ", " : "") + unmapped[i];
  }
  for (const std::string& note : survey.notes) description += ". Note: " + note;
  map.description = description + ". Check every entry against the logger's documentation.";
  return map;
}

}  // namespace drillkit::acquisition
