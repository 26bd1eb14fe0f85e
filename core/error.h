#pragma once

#include <stdexcept>
#include <string>

namespace drillkit {

// `text` with every line break made a space: an error is one line on stderr.
std::string OneLine(std::string text);

// The one base of every exception drillkit's libraries throw. Only cli/ catches them and
// turns them into messages and exit codes (core/exit_code.h).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad user input: a file (or a command-line value) that does not say what drillkit needs.
// what() is one line, "FILE: PLACE: EXPECTED", where PLACE is a JSON path, a line and
// column, a channel, a sample index or a time. The CLI exits 2 on it.
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& place, const std::string& expected);

  const std::string& file() const { return file_; }
  const std::string& place() const { return place_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string file_;
  std::string place_;
  std::string expected_;
};

// A run that completed but produced no result (no fit succeeded, say). The CLI exits 3.
class NoResultError : public Error {
 public:
  using Error::Error;
};

}  // namespace drillkit
