#pragma once

#include <optional>
#include <string_view>

namespace drillkit::acquisition {

// A decimal number written as loggers write it: an optional sign (a leading '+' too), a
// decimal comma instead of the point when `decimal_comma` (only when the text has no point),
// nothing before or after. Empty when the text is anything else.
std::optional<double> ParseDecimal(std::string_view text, bool decimal_comma);

// Whether a cell means "no value": empty, NaN, nan, -nan, NA, ERR, or dashes ("-", "---").
bool IsMissingValue(std::string_view text);

}  // namespace drillkit::acquisition
