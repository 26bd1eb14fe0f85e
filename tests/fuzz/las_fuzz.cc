// Any bytes as a LAS log: every curve read, to the end, or a drillkit::InputError.
#include <vector>

#include "acquisition/sources.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const drillkit::fuzz::InputFile file(data, size, ".las");
  try {
    const auto curves = drillkit::acquisition::OpenLas(file.path(), {})->info().column_names;
    const auto source = drillkit::acquisition::OpenLas(file.path(), curves);
    std::vector<double> values, index;
    for (int blocks = 0; blocks < 1000 && source->Read(256, values, index) > 0; ++blocks) {
    }
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
