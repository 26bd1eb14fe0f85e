// LAS 1.2 and 2.0 well logs (the CWLS Log ASCII Standard), read as a SampleSource.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include "acquisition/number_text.h"
#include "acquisition/quantity.h"
#include "acquisition/sources.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/suggest.h"

namespace drillkit::acquisition {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  return std::string(text);
}

std::string Upper(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return text;
}

// UTF-16LE (seen in the wild, with or without a byte-order mark) to 8-bit text: a LAS
// header starts with '~' or '#', so a zero second byte gives the encoding away; characters
// outside ASCII become '?'.
void AppendUtf8(std::uint32_t code, std::string& out) {
  if (code < 0x80) {
    out += static_cast<char>(code);
  } else if (code < 0x800) {
    out += static_cast<char>(0xC0 | (code >> 6));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else if (code < 0x10000) {
    out += static_cast<char>(0xE0 | (code >> 12));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (code >> 18));
    out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  }
}

// UTF-16LE (with its byte order mark, or ASCII text with zero high bytes) as UTF-8, pairs of
// surrogates joined and a lone one replaced by U+FFFD; UTF-8 without its byte order mark;
// anything else as Latin-1 (cp1252 files), in UTF-8.
std::string Decode(std::string raw) {
  const bool bom = raw.size() >= 2 && static_cast<unsigned char>(raw[0]) == 0xFF &&
                   static_cast<unsigned char>(raw[1]) == 0xFE;
  const bool zero_high = raw.size() >= 2 && raw[0] != 0 && raw[1] == 0;
  if (bom || zero_high) {
    constexpr std::uint32_t kReplacement = 0xFFFD;
    const auto unit = [&](std::size_t i) {
      return static_cast<std::uint32_t>(static_cast<unsigned char>(raw[i])) |
             static_cast<std::uint32_t>(static_cast<unsigned char>(raw[i + 1])) << 8;
    };
    std::string text;
    for (std::size_t i = bom ? 2 : 0; i + 1 < raw.size(); i += 2) {
      std::uint32_t code = unit(i);
      if (code >= 0xD800 && code < 0xDC00 && i + 3 < raw.size() && unit(i + 2) >= 0xDC00 &&
          unit(i + 2) < 0xE000) {
        code = 0x10000 + ((code - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
        i += 2;
      } else if (code >= 0xD800 && code < 0xE000) {
        code = kReplacement;
      }
      AppendUtf8(code, text);
    }
    return text;
  }
  if (raw.size() >= 3 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) raw.erase(0, 3);
  return AsUtf8(raw);
}

// One header line "MNEM.UNIT  VALUE : DESCRIPTION".
struct HeaderLine {
  std::string mnemonic;
  std::string unit;
  std::string value;
};

std::optional<HeaderLine> ParseHeaderLine(const std::string& line) {
  const auto dot = line.find('.');
  if (dot == std::string::npos) return std::nullopt;
  HeaderLine h;
  h.mnemonic = Trim(std::string_view(line).substr(0, dot));
  std::size_t pos = dot + 1;
  if (pos < line.size() && line[pos] == '[') {
    const auto close = line.find(']', pos);
    if (close == std::string::npos) return std::nullopt;
    h.unit = line.substr(pos + 1, close - pos - 1);
    pos = close + 1;
  } else {
    const auto end = line.find_first_of(" \t", pos);
    const auto colon = line.find(':', pos);
    const auto stop = std::min(end, colon);
    h.unit = line.substr(pos, stop == std::string::npos ? std::string::npos : stop - pos);
    pos = stop == std::string::npos ? line.size() : stop;
  }
  const auto colon = line.rfind(':');
  h.value = Trim(colon == std::string::npos || colon < pos
                     ? std::string_view(line).substr(pos)
                     : std::string_view(line).substr(pos, colon - pos));
  return h;
}

// A LAS value: NaN for a missing one or the declared NULL.
std::optional<double> ParseValue(const std::string& token, double null_value, bool has_null) {
  if (IsMissingValue(token)) return kNaN;
  const std::optional<double> value = ParseDecimal(token, true);
  if (value && has_null &&
      std::abs(*value - null_value) <= 1e-9 * std::max(1.0, std::abs(null_value))) {
    return kNaN;
  }
  return value;
}

// A LAS 3.0 section by its name, as the 1.2/2.0 letters: the log's definition is its curves
// ('C'), the log's data its data ('A'); the other data sets (core, tops, ...) are skipped ('O').
char Las3Section(const std::string& title) {
  const std::string name = Upper(Trim(std::string_view(title).substr(1)));
  const auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  if (starts("VERSION") || name == "V") return 'V';
  if (starts("WELL") || name == "W") return 'W';
  if (starts("CURVE") || starts("LOG_DEFINITION") || name == "C") return 'C';
  if (starts("ASCII") || starts("LOG_DATA") || name == "A" || starts("A ")) return 'A';
  return 'O';
}

class LasSource final : public SampleSource {
 public:
  LasSource(const std::string& path, const std::vector<std::string>& wanted, bool text_as_missing)
      : text_as_missing_(text_as_missing) {
    info_.path = path;
    RequireAtMostWholeFileBytes(path);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the file for reading");
    std::ostringstream raw;
    raw << in.rdbuf();
    std::istringstream text(Decode(raw.str()));
    std::string line;
    char section = '\0';
    bool saw_version = false;
    std::vector<std::string> curves;
    std::vector<std::string> units;
    while (ReadBoundedLine(text, line, path, line_number_ + 1)) {
      ++line_number_;
      const std::string trimmed = Trim(line);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      if (trimmed[0] == '~') {
        section = version3_ ? Las3Section(trimmed)
                  : trimmed.size() > 1
                      ? static_cast<char>(std::toupper(static_cast<unsigned char>(trimmed[1])))
                      : '?';
        if (section == 'A') break;
        continue;
      }
      if (section == '\0') {
        throw InputError(path, Place(),
                         "expected a LAS file: the first section must be ~V (version)");
      }
      const auto header = ParseHeaderLine(trimmed);
      if (!header) continue;  // free text in ~O and non-standard sections
      const std::string mnemonic = Upper(header->mnemonic);
      if (section == 'V') {
        if (mnemonic == "VERS") {
          saw_version = true;
          const double version = std::atof(header->value.c_str());
          if (version != 1.2 && version != 2.0 && version != 3.0) {
            throw InputError(path, Place(),
                             "expected LAS version 1.2, 2.0 or 3.0, got \"" + header->value + "\"");
          }
          version3_ = version == 3.0;
          info_.format = "LAS " + header->value;
        } else if (mnemonic == "WRAP") {
          wrapped_ = Upper(header->value) == "YES";
        } else if (mnemonic == "DLM") {
          const std::string dlm = Upper(header->value);
          if (dlm != "SPACE" && dlm != "COMMA" && dlm != "TAB") {
            throw InputError(path, Place(),
                             "expected DLM SPACE, COMMA or TAB, got \"" + header->value + "\"");
          }
          delimiter_ = dlm == "COMMA" ? ',' : dlm == "TAB" ? '\t' : ' ';
        }
      } else if (section == 'W' && mnemonic == "NULL" && !header->value.empty()) {
        // A NULL that is not a number would leave the nulls to be averaged in as values.
        const auto value = ParseDecimal(header->value, true);
        if (!value) {
          throw InputError(path, Place() + " (~W NULL)",
                           "expected a number for the NULL value, got \"" + header->value + "\"");
        }
        null_ = *value;
        has_null_ = true;
      } else if (section == 'W' && mnemonic == "STEP") {
        const auto value = ParseValue(header->value, 0.0, false);
        if (value && std::isfinite(*value)) step_ = *value;
      } else if (section == 'C') {
        std::string name = header->mnemonic;
        // Duplicate mnemonics get ":2", ":3" as lasio names them.
        int copies = 1;
        for (const std::string& seen : curves) {
          if (seen == name || seen.rfind(name + ":", 0) == 0) ++copies;
        }
        if (copies > 1) {
          for (std::string& seen : curves) {
            if (seen == name) seen = name + ":1";
          }
          name += ":" + std::to_string(copies);
        }
        curves.push_back(name);
        units.push_back(header->unit);
      }
    }
    if (!saw_version) throw InputError(path, "", "expected a LAS file with a ~V section and VERS");
    // No ~A section at all is a header-only log: no data rows.
    if (curves.empty()) throw InputError(path, "~C", "expected at least one curve");
    width_ = curves.size();
    const std::string index_unit = Upper(units[0]);
    clock_index_ = index_unit == "HHMMSS" || index_unit == "HH:MM:SS" || index_unit == "HMS";
    info_.depth_indexed =
        index_unit != "S" && index_unit != "SEC" && index_unit != "MS" && !clock_index_;
    if (info_.depth_indexed) {
      const std::string lower = index_unit == "F" || index_unit == "FT" || index_unit == "FEET"
                                    ? "ft"
                                : index_unit == "M"  ? "m"
                                : index_unit == "CM" ? "cm"
                                : index_unit == "MM" ? "mm"
                                : index_unit == "IN" ? "in"
                                                     : "";
      if (lower.empty()) {
        throw InputError(
            path, "~C " + curves[0],
            "expected the index curve in a length or time unit, got \"" + units[0] + "\"");
      }
      index_factor_ = ConversionToInternal(Quantity::kHoleDepth, lower)->factor;
    } else {
      index_factor_ = index_unit == "MS" ? 1e-3 : 1.0;
      if (step_ != 0.0 && !clock_index_) {
        info_.sample_rate_hz = 1.0 / std::abs(step_ * index_factor_);
      }
    }
    info_.format += wrapped_ ? ", wrapped" : ", unwrapped";
    info_.format += info_.depth_indexed ? ", depth-indexed" : ", time-indexed";
    info_.index_name = curves[0];
    info_.index_unit = units[0];
    for (std::size_t i = 1; i < curves.size(); ++i) {
      info_.column_names.push_back(curves[i]);
      info_.column_units.push_back(units[i]);
    }
    for (const std::string& name : wanted) {
      const auto it = std::find(curves.begin() + 1, curves.end(), name);
      if (it == curves.end()) {
        throw InputError(
            path, "~C",
            "expected a curve \"" + name + "\"" +
                DidYouMean(name, std::vector<std::string>(curves.begin() + 1, curves.end())));
      }
      wanted_.push_back(static_cast<std::size_t>(it - curves.begin()));
    }
    info_.channels = static_cast<int>(wanted_.size());
    text_cells_.assign(wanted_.size(), 0);
    first_texts_.assign(wanted_.size(), "");
    curves_ = std::move(curves);
    data_ = std::move(text);
  }

  const SourceInfo& info() const override { return info_; }

  std::size_t Read(std::size_t frames,
                   std::vector<double>& values,
                   std::vector<double>& index) override {
    values.clear();
    index.clear();
    std::vector<std::string> tokens;
    while (index.size() < frames && NextRow(tokens)) {
      // The index is never the NULL value (lasio keeps 999.25 as a depth where NULL is 999.25).
      const auto idx = clock_index_ ? ClockSeconds(tokens[0]) : ParseValue(tokens[0], 0.0, false);
      if (!idx) {
        throw InputError(info_.path, Place(),
                         std::string("expected ") +
                             (clock_index_ ? "a time of day hh:mm:ss" : "a number") +
                             " for the index, got \"" + tokens[0] + "\"");
      }
      if (std::isnan(*idx)) continue;  // a step without an index carries no position
      index.push_back(*idx * index_factor_);
      for (std::size_t k = 0; k < wanted_.size(); ++k) {
        const std::size_t c = wanted_[k];
        auto value = ParseValue(tokens[c], null_, has_null_);
        if (!value && text_as_missing_) {
          if (text_cells_[k]++ == 0) first_texts_[k] = tokens[c];
          value = kNaN;
        }
        if (!value) {
          throw InputError(info_.path, Place() + ", value " + std::to_string(c + 1),
                           "expected a number, got \"" + tokens[c] + "\"");
        }
        values.push_back(*value);
      }
    }
    return index.size();
  }

 private:
  std::string Place() const { return "line " + std::to_string(line_number_); }

  // A time of day, "hh:mm:ss[.s]" or "hhmmss[.s]", as seconds from the first row's midnight:
  // a time earlier than the one before it is on the next day.
  std::optional<double> ClockSeconds(const std::string& token) {
    std::string digits;
    for (const char c : token) {
      if (c != ':') digits += c;
    }
    const auto value = ParseDecimal(digits, false);
    if (!value || *value < 0.0 || digits.find('.') == 0 || digits.size() < 6) return std::nullopt;
    const double hhmmss = *value;
    const double hours = std::floor(hhmmss / 10000.0);
    const double minutes = std::floor((hhmmss - 10000.0 * hours) / 100.0);
    const double seconds = hhmmss - 10000.0 * hours - 100.0 * minutes;
    if (hours >= 24.0 || minutes >= 60.0 || seconds >= 60.0) return std::nullopt;
    double at = 3600.0 * hours + 60.0 * minutes + seconds + day_offset_s_;
    if (have_clock_ && at < last_clock_s_) {
      day_offset_s_ += 86400.0;
      at += 86400.0;
    }
    have_clock_ = true;
    last_clock_s_ = at;
    return at;
  }

  // One data line's values as lasio's default read policy takes them: a '-' between two
  // digits starts a new value ("7.330-19508.961" is 7.330 and -19508.961), and a value with
  // two decimal points is two missing values ("7.020101130.188"). Said once.
  void AppendValues(const std::string& line, std::vector<std::string>& tokens) {
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      std::vector<std::string> parts;
      std::size_t start = 0;
      for (std::size_t i = 1; i + 1 < word.size(); ++i) {
        if (word[i] == '-' && std::isdigit(static_cast<unsigned char>(word[i - 1])) &&
            std::isdigit(static_cast<unsigned char>(word[i + 1]))) {
          parts.push_back(word.substr(start, i - start));
          start = i;
        }
      }
      parts.push_back(word.substr(start));
      for (const std::string& part : parts) {
        if (std::count(part.begin(), part.end(), '.') >= 2) {
          tokens.insert(tokens.end(), {"NaN", "NaN"});
        } else {
          tokens.push_back(part);
        }
      }
      if ((parts.size() > 1 || std::count(word.begin(), word.end(), '.') >= 2) && !said_run_on_) {
        said_run_on_ = true;
        warnings_.push_back(Place() + ": values run together (\"" + word +
                            "\"): split as lasio does, a '-' between digits starting a value "
                            "and a value with two decimal points read as two missing values");
      }
    }
  }

  // The tokens of the next depth step: one line, or as many lines as it takes when wrapped.
  // Unwrapped rows are as wide as the first data row: fewer values than ~C has curves leave the
  // last curves missing, more are ignored (lasio reads both), each said once.
  bool NextRow(std::vector<std::string>& tokens) {
    tokens.clear();
    std::string line;
    while (tokens.size() < width_) {
      if (!ReadBoundedLine(data_, line, info_.path, line_number_ + 1)) {
        if (tokens.empty()) return false;
        throw InputError(info_.path, Place(),
                         "the data end inside a depth step: expected " + std::to_string(width_) +
                             " values, got " + std::to_string(tokens.size()));
      }
      ++line_number_;
      const std::string trimmed = Trim(line);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      if (trimmed[0] == '~') return false;
      const std::size_t before = tokens.size();
      if (delimiter_ == ' ') {
        AppendValues(trimmed, tokens);
      } else {
        std::istringstream cells(trimmed);
        std::string cell;
        while (std::getline(cells, cell, delimiter_)) tokens.push_back(Trim(cell));
      }
      const std::size_t count = tokens.size() - before;
      if (wrapped_) {
        if (tokens.size() > width_) {
          throw InputError(info_.path, Place(),
                           "a wrapped depth step has more values than the " +
                               std::to_string(width_) + " curves of ~C");
        }
        continue;
      }
      if (row_width_ == 0) {
        row_width_ = count;
        first_row_line_ = line_number_;
        SayRowWidth();
      }
      if (count != row_width_) {
        throw InputError(info_.path, Place(),
                         "expected " + std::to_string(row_width_) + " values as on line " +
                             std::to_string(first_row_line_) + " (~C has " +
                             std::to_string(width_) + " curves), got " + std::to_string(count));
      }
      tokens.resize(width_, "NaN");
    }
    return true;
  }

  void SayRowWidth() {
    if (row_width_ < width_) {
      std::string missing;
      for (std::size_t c = row_width_; c < width_; ++c) {
        missing += (missing.empty() ? "" : ", ") + curves_[c];
      }
      warnings_.push_back("~C lists " + std::to_string(width_) + " curves but the data rows hold " +
                          std::to_string(row_width_) + " values (line " +
                          std::to_string(first_row_line_) + "): " + missing +
                          " have no data and read as missing, as lasio reads them");
    } else if (row_width_ > width_) {
      warnings_.push_back("the data rows hold " + std::to_string(row_width_) + " values (line " +
                          std::to_string(first_row_line_) + ") but ~C lists " +
                          std::to_string(width_) + " curves: the last " +
                          std::to_string(row_width_ - width_) + " of each row are ignored");
    }
  }

  SourceInfo info_;
  std::istringstream data_;
  std::size_t line_number_ = 0;
  std::size_t width_ = 0;
  std::vector<std::size_t> wanted_;
  bool wrapped_ = false;
  bool has_null_ = false;
  double null_ = 0.0;
  double step_ = 0.0;
  double index_factor_ = 1.0;
  bool text_as_missing_ = false;
  bool version3_ = false;
  char delimiter_ = ' ';  // LAS 3.0's DLM: ' ' (any white space), ',' or '\t'
  std::vector<std::string> curves_;
  std::size_t row_width_ = 0;  // values on each unwrapped row, from the first
  std::size_t first_row_line_ = 0;
  bool said_run_on_ = false;
  bool clock_index_ = false;  // the index is a time of day (unit HHMMSS)
  bool have_clock_ = false;
  double last_clock_s_ = 0.0;
  double day_offset_s_ = 0.0;
};

}  // namespace

std::unique_ptr<SampleSource> OpenLas(const std::string& path,
                                      const std::vector<std::string>& curves,
                                      bool text_as_missing) {
  return std::make_unique<LasSource>(path, curves, text_as_missing);
}

}  // namespace drillkit::acquisition
