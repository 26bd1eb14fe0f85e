// Any bytes as an observation table: read whole, or a drillkit::InputError. A table that
// reads writes back to a table that reads to the same rows.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "regression/observation_table.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const drillkit::fuzz::InputFile file(data, size, ".csv");
  try {
    const auto table = drillkit::regression::ReadObservationsCsv(file.path());
    std::ostringstream written;
    drillkit::regression::WriteObservationsCsv(table, written);
    const std::string again = written.str();
    const drillkit::fuzz::InputFile copy(reinterpret_cast<const std::uint8_t*>(again.data()),
                                         again.size(), ".again.csv");
    const auto reread = drillkit::regression::ReadObservationsCsv(copy.path());
    if (reread.rows.size() != table.rows.size() || reread.logs != table.logs) std::abort();
    for (std::size_t i = 0; i < table.rows.size(); ++i) {
      if (reread.rows[i].rock != table.rows[i].rock) std::abort();
    }
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
