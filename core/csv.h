#pragma once

#include <cstddef>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace drillkit {

// The longest line (or CSV record) any text reader of drillkit accepts: a longer one is an
// InputError naming the limit, found after reading at most this many bytes of it, so a
// single-line file of hundreds of megabytes is refused without holding it.
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

// Reads the next line of `in` into `line` (without its '\n'), as std::getline does, but
// throws an InputError naming `file` and `line_number` when the line is longer than
// kMaxLineBytes. False at the end of the input.
bool ReadBoundedLine(std::istream& in,
                     std::string& line,
                     const std::string& file,
                     std::size_t line_number);

// Splits one line of delimited text into its fields per RFC 4180: fields are separated by
// `delimiter`; a field in double quotes may hold the delimiter and "" for a quote; a
// carriage return outside quotes is dropped. Returns false when a quote opened on the line
// is not closed on it (the record continues on the next line; CsvReader joins them).
bool SplitCsvLine(std::string_view line, char delimiter, std::vector<std::string>& fields);

// Reads RFC 4180 records one at a time: a quoted field may span lines. Every record is
// bounded by kMaxLineBytes; an unclosed quote at the end of the input is an InputError
// naming the line it opened on.
class CsvReader {
 public:
  CsvReader(std::istream& in, std::string file, char delimiter = ',');

  // The next record's fields, or false at the end of the input.
  bool Next(std::vector<std::string>& fields);
  // The line (1-based) the last record returned by Next started on.
  std::size_t line() const { return record_line_; }

 private:
  std::istream& in_;
  std::string file_;
  char delimiter_;
  std::size_t line_number_ = 0;
  std::size_t record_line_ = 0;
};

// `text` as one CSV field: quoted (quotes doubled) when it holds the delimiter, a quote, a
// carriage return or a newline, or begins or ends with a space; as it is otherwise.
std::string CsvField(std::string_view text, char delimiter = ',');

// Writes `fields` as one CSV record, each through CsvField, ended by '\n'.
void WriteCsvRecord(std::ostream& out, const std::vector<std::string>& fields);

}  // namespace drillkit
