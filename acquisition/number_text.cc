#include "acquisition/number_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "core/csv.h"

namespace drillkit::acquisition {

std::optional<double> ParseDecimal(std::string_view text, bool decimal_comma) {
  if (text.empty()) return std::nullopt;
  std::string cell(text);
  if (decimal_comma && cell.find(',') != std::string::npos && cell.find('.') == std::string::npos) {
    for (char& c : cell) c = c == ',' ? '.' : c;
  }
  const char* begin = cell.data();
  if (*begin == '+') ++begin;
  double value = 0.0;
  const auto [end, error] = std::from_chars(begin, cell.data() + cell.size(), value);
  if (end != cell.data() + cell.size()) return std::nullopt;
  if (error == std::errc::result_out_of_range) {
    // Below the smallest normal double (1e-310, say) the number is as good as zero and
    // strtod gives its nearest value; above the largest it is not a number drillkit takes.
    value = std::strtod(begin, nullptr);
    if (!std::isfinite(value)) return std::nullopt;
    return value;
  }
  if (error != std::errc()) return std::nullopt;
  return value;
}

bool IsMissingValue(std::string_view text) {
  return text.empty() || text == "nan" || text == "NaN" || text == "NAN" || text == "-nan" ||
         text == "NA" || text == "ERR" || text.find_first_not_of('-') == std::string_view::npos;
}

std::string_view TrimCell(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\r')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\r')) text.remove_suffix(1);
  return text;
}

namespace {

// Well-formed UTF-8 as RFC 3629 defines it: no overlong forms, no surrogates, nothing past
// U+10FFFF (what a JSON writer accepts).
bool IsValidUtf8(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the second byte's range
    if (lead < 0x80) {
      length = 1;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;
      if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;
      if (lead == 0xF4) high = 0x8F;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (std::size_t k = 1; k < length; ++k) {
      const unsigned char next = byte(i + k);
      if (k == 1 ? (next < low || next > high) : (next >> 6) != 0x2) return false;
    }
    i += length;
  }
  return true;
}

}  // namespace

std::string AsUtf8(std::string_view text) {
  if (IsValidUtf8(text)) return std::string(text);
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x80) {
      out += c;
    } else {
      out += static_cast<char>(0xC0 | (byte >> 6));
      out += static_cast<char>(0x80 | (byte & 0x3F));
    }
  }
  return out;
}

void StripByteOrderMark(std::string& line) {
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
}

char DetectDelimiter(std::string_view header) {
  const auto count = [&](char c) { return std::count(header.begin(), header.end(), c); };
  const long commas = count(','), semicolons = count(';'), tabs = count('\t');
  if (tabs >= commas && tabs >= semicolons && tabs > 0) return '\t';
  if (semicolons > commas) return ';';
  return ',';
}

std::vector<std::string> SplitRow(std::string_view line, char delimiter) {
  std::vector<std::string> cells;
  SplitCsvLine(line, delimiter, cells);
  for (auto& cell : cells) cell = std::string(TrimCell(cell));
  return cells;
}

std::optional<double> ParseCell(const std::string& cell, char delimiter) {
  if (IsMissingValue(cell)) return std::numeric_limits<double>::quiet_NaN();
  return ParseDecimal(cell, delimiter != ',');
}

}  // namespace drillkit::acquisition
