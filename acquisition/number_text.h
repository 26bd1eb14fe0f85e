#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace drillkit::acquisition {

// A decimal number written as loggers write it: an optional sign (a leading '+' too), a
// decimal comma instead of the point when `decimal_comma` (only when the text has no point),
// nothing before or after. Empty when the text is anything else.
std::optional<double> ParseDecimal(std::string_view text, bool decimal_comma);

// Whether a cell means "no value": empty, NaN, nan, -nan, NA, ERR, or dashes ("-", "---").
bool IsMissingValue(std::string_view text);

// `text` without leading and trailing spaces and carriage returns.
std::string_view TrimCell(std::string_view text);

// `text` when it is valid UTF-8; otherwise read as Latin-1 (Windows loggers' headers) and
// written as UTF-8, so names survive into JSON and compare equal however the file was saved.
std::string AsUtf8(std::string_view text);

// Removes a UTF-8 byte order mark from the start of `line` (a file's first line).
void StripByteOrderMark(std::string& line);

// The delimiter of a header line: the most frequent of tab, ';' and ',' (',' when none).
char DetectDelimiter(std::string_view header);

// One line of a delimited text log split per RFC 4180 (core/csv.h), each cell trimmed. A quote
// left open at the end of the line is taken as closed there: a logger's row is one line.
std::vector<std::string> SplitRow(std::string_view line, char delimiter);

// A cell as a number, NaN for a missing value, empty for anything else. Decimal commas are
// accepted where the delimiter is not a comma.
std::optional<double> ParseCell(const std::string& cell, char delimiter);

}  // namespace drillkit::acquisition
