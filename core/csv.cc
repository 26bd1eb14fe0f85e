#include "core/csv.h"

#include <utility>

#include "core/error.h"

namespace drillkit {

bool ReadBoundedLine(std::istream& in,
                     std::string& line,
                     const std::string& file,
                     std::size_t line_number) {
  line.clear();
  std::streambuf* buffer = in.rdbuf();
  bool any = false;
  while (true) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(any ? std::ios::eofbit : (std::ios::eofbit | std::ios::failbit));
      return any;
    }
    any = true;
    if (c == '\n') return true;
    if (line.size() >= kMaxLineBytes) {
      throw InputError(file, "line " + std::to_string(line_number),
                       "expected a line of at most " + std::to_string(kMaxLineBytes) +
                           " bytes (drillkit's limit), got a longer one");
    }
    line.push_back(static_cast<char>(c));
  }
}

bool SplitCsvLine(std::string_view line, char delimiter, std::vector<std::string>& fields) {
  fields.assign(1, std::string());
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (c == delimiter && !quoted) {
      fields.emplace_back();
    } else if (c != '\r' || quoted) {
      fields.back() += c;
    }
  }
  return !quoted;
}

CsvReader::CsvReader(std::istream& in, std::string file, char delimiter)
    : in_(in), file_(std::move(file)), delimiter_(delimiter) {}

bool CsvReader::Next(std::vector<std::string>& fields) {
  std::string record;
  std::string line;
  if (!ReadBoundedLine(in_, line, file_, line_number_ + 1)) return false;
  record_line_ = ++line_number_;
  record = std::move(line);
  while (!SplitCsvLine(record, delimiter_, fields)) {
    if (!ReadBoundedLine(in_, line, file_, line_number_ + 1)) {
      throw InputError(file_, "line " + std::to_string(record_line_),
                       "expected a closing quote for the field opened on this line, reached "
                       "the end of the file");
    }
    ++line_number_;
    if (record.size() + line.size() + 1 > kMaxLineBytes) {
      throw InputError(file_, "line " + std::to_string(record_line_),
                       "expected a record of at most " + std::to_string(kMaxLineBytes) +
                           " bytes (drillkit's limit), got a longer one");
    }
    record += '\n';
    record += line;
  }
  return true;
}

std::string CsvField(std::string_view text, char delimiter) {
  const bool needs_quotes =
      text.find_first_of(std::string{delimiter, '"', '\r', '\n'}) != std::string_view::npos ||
      (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!needs_quotes) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

void WriteCsvRecord(std::ostream& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out << ',';
    out << CsvField(fields[i]);
  }
  out << '\n';
}

}  // namespace drillkit
