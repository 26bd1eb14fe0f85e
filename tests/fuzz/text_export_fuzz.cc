// Any bytes as a CSV export: every column read, to the end, or a drillkit::InputError.
#include <vector>

#include "acquisition/sources.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const drillkit::fuzz::InputFile file(data, size, ".csv");
  drillkit::acquisition::CsvLayout layout;
  try {
    const auto columns =
        drillkit::acquisition::OpenTextExport(file.path(), layout, {}, {})->info().column_names;
    const auto source = drillkit::acquisition::OpenTextExport(file.path(), layout, {}, columns);
    std::vector<double> values, index;
    for (int blocks = 0; blocks < 1000 && source->Read(256, values, index) > 0; ++blocks) {
    }
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
