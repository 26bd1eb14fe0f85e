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

class LasSource final : public SampleSource {
 public:
  LasSource(const std::string& path, const std::vector<std::string>& wanted) {
    info_.path = path;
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
        section = trimmed.size() > 1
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
          if (version >= 3.0) {
            throw InputError(
                path, Place(),
                "LAS " + header->value + " is not supported (drillkit reads LAS 1.2 and 2.0)");
          }
          if (version != 1.2 && version != 2.0) {
            throw InputError(path, Place(),
                             "expected LAS version 1.2 or 2.0, got \"" + header->value + "\"");
          }
          info_.format = "LAS " + header->value;
        } else if (mnemonic == "WRAP") {
          wrapped_ = Upper(header->value) == "YES";
        }
      } else if (section == 'W' && mnemonic == "NULL") {
        const auto value = ParseValue(header->value, 0.0, false);
        if (value && std::isfinite(*value)) {
          null_ = *value;
          has_null_ = true;
        }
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
    info_.depth_indexed = index_unit != "S" && index_unit != "SEC" && index_unit != "MS";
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
      if (step_ != 0.0) info_.sample_rate_hz = 1.0 / std::abs(step_ * index_factor_);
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
        throw InputError(path, "~C", "expected a curve \"" + name + "\"");
      }
      wanted_.push_back(static_cast<std::size_t>(it - curves.begin()));
    }
    info_.channels = static_cast<int>(wanted_.size());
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
      const auto idx = ParseValue(tokens[0], null_, has_null_);
      if (!idx)
        throw InputError(info_.path, Place(),
                         "expected a number for the index, got \"" + tokens[0] + "\"");
      if (std::isnan(*idx)) continue;  // a step without an index carries no position
      index.push_back(*idx * index_factor_);
      for (const std::size_t c : wanted_) {
        const auto value = ParseValue(tokens[c], null_, has_null_);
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

  // The tokens of the next depth step: one line, or as many lines as it takes when wrapped.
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
      std::istringstream words(trimmed);
      std::string word;
      std::size_t count = 0;
      while (words >> word) {
        tokens.push_back(word);
        ++count;
      }
      if (!wrapped_ && tokens.size() != width_) {
        throw InputError(info_.path, Place(),
                         "expected " + std::to_string(width_) +
                             " values, one per curve of ~C, got " + std::to_string(count));
      }
      if (wrapped_ && tokens.size() > width_) {
        throw InputError(info_.path, Place(),
                         "a wrapped depth step has more values than the " + std::to_string(width_) +
                             " curves of ~C");
      }
    }
    return true;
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
};

}  // namespace

std::unique_ptr<SampleSource> OpenLas(const std::string& path,
                                      const std::vector<std::string>& curves) {
  return std::make_unique<LasSource>(path, curves);
}

}  // namespace drillkit::acquisition
