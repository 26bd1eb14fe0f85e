#include "acquisition/timestamp.h"

#include <cctype>
#include <cstdint>

namespace drillkit::acquisition {
namespace {

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (H. Hinnant's
// days_from_civil).
std::int64_t DaysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {}
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  bool Take(char c) {
    if (Peek() != c) return false;
    ++pos_;
    return true;
  }
  // An unsigned integer of 1 to max_digits digits.
  std::optional<std::int64_t> Number(int max_digits) {
    std::int64_t value = 0;
    int digits = 0;
    while (!AtEnd() && std::isdigit(static_cast<unsigned char>(Peek())) && digits < max_digits) {
      value = value * 10 + (Peek() - '0');
      ++pos_;
      ++digits;
    }
    if (digits == 0) return std::nullopt;
    return value;
  }
  // The fraction after a '.', as seconds.
  double Fraction() {
    double value = 0.0;
    double scale = 0.1;
    while (!AtEnd() && std::isdigit(static_cast<unsigned char>(Peek()))) {
      value += scale * (Peek() - '0');
      scale /= 10.0;
      ++pos_;
    }
    return value;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string_view Trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
    text = text.substr(1, text.size() - 2);
  }
  return text;
}

}  // namespace

std::optional<double> ParseTimestamp(std::string_view raw) {
  Cursor c(Trim(raw));
  const auto first = c.Number(5);
  if (!first) return std::nullopt;
  std::int64_t year = 0, month = 0, day = 0;
  if (c.Take('-')) {
    const auto m = c.Number(2);
    if (!m || !c.Take('-')) return std::nullopt;
    const auto d = c.Number(2);
    if (!d) return std::nullopt;
    year = *first, month = *m, day = *d;
  } else if (c.Take('.')) {
    const auto m = c.Number(2);
    if (!m || !c.Take('.')) return std::nullopt;
    const auto y = c.Number(4);
    if (!y) return std::nullopt;
    day = *first, month = *m, year = *y;
  } else {
    return std::nullopt;
  }
  if (month < 1 || month > 12 || day < 1 || day > 31) return std::nullopt;
  if (!c.Take('T') && !c.Take(' ')) return std::nullopt;
  const auto hour = c.Number(2);
  if (!hour || !c.Take(':')) return std::nullopt;
  const auto minute = c.Number(2);
  if (!minute) return std::nullopt;
  std::int64_t second = 0;
  double fraction = 0.0;
  if (c.Take(':')) {
    const auto s = c.Number(2);
    if (!s) return std::nullopt;
    second = *s;
    if (c.Take('.') || c.Take(',')) fraction = c.Fraction();
  }
  if (*hour > 24 || *minute > 59 || second > 60) return std::nullopt;
  double zone_s = 0.0;
  if (c.Take('Z')) {
  } else if (c.Peek() == '+' || c.Peek() == '-') {
    const double sign = c.Take('-') ? -1.0 : (c.Take('+'), 1.0);
    const auto zh = c.Number(2);
    if (!zh) return std::nullopt;
    c.Take(':');
    const auto zm = c.Number(2).value_or(0);
    zone_s = sign * static_cast<double>(*zh * 3600 + zm * 60);
  }
  if (!c.AtEnd()) return std::nullopt;
  const std::int64_t days =
      DaysFromCivil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  return static_cast<double>(days * 86400 + *hour * 3600 + *minute * 60 + second) + fraction -
         zone_s;
}

}  // namespace drillkit::acquisition
