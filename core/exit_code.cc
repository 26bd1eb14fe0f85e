#include "core/exit_code.h"

#include <exception>
#include <filesystem>
#include <ios>
#include <new>

#include "core/error.h"

namespace drillkit {

Failure DescribeCurrentException() {
  try {
    throw;
  } catch (const NoResultError& error) {
    return {3, OneLine(error.what())};
  } catch (const Error& error) {
    return {2, OneLine(error.what())};
  } catch (const std::bad_alloc&) {
    return {2, "out of memory: the input asks for more than this machine holds"};
  } catch (const std::filesystem::filesystem_error& error) {
    std::string line = error.path1().string();
    if (line.empty()) line = "<file>";
    return {2, OneLine(line + ": " + error.code().message())};
  } catch (const std::ios_base::failure& error) {
    return {2, OneLine(std::string("reading or writing failed: ") + error.what())};
  } catch (const std::exception& error) {
    return {1, OneLine(std::string("internal error: ") + error.what())};
  } catch (...) {
    return {1, "internal error: an unknown exception"};
  }
}

}  // namespace drillkit
