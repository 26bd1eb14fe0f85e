#include "acquisition/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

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

}  // namespace drillkit::acquisition
