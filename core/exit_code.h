#pragma once

#include <string>

namespace drillkit {

// What a failed command tells its user: the exit code and the one line for stderr.
struct Failure {
  int exit_code = 1;
  std::string line;
};

// The one mapping from a failure to an exit code (README.md, Exit codes), for the exception in
// flight; call it inside a catch block. Bad input and resources the input asks for (memory,
// files, folders, a child program) are 2: InputError, any other drillkit::Error,
// std::bad_alloc, std::filesystem::filesystem_error, std::ios_base::failure. A run that
// produced no result (NoResultError) is 3. Anything else is a broken invariant: 1, its line
// beginning "internal error".
Failure DescribeCurrentException();

}  // namespace drillkit
