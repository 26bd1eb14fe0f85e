// Any bytes as a DIGGS XML document: every property read, to the end, or a drillkit::InputError.
#include <optional>
#include <vector>

#include "acquisition/sources.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const drillkit::fuzz::InputFile file(data, size, ".xml");
  try {
    const auto names =
        drillkit::acquisition::OpenDiggs(file.path(), {}, std::nullopt)->info().column_names;
    const auto source = drillkit::acquisition::OpenDiggs(file.path(), names, std::nullopt);
    std::vector<double> values, index;
    for (int blocks = 0; blocks < 1000 && source->Read(256, values, index) > 0; ++blocks) {
    }
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
