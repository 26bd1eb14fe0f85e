// Any input either reads as a scenario or is refused with a drillkit::InputError. Strata
// named by path are left out: the fuzzer would read whatever file it names.
#include "core/error.h"
#include "core/json_reader.h"
#include "sim/scenario_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto document = drillkit::ParseJson(drillkit::fuzz::Text(data, size), "fuzz.json");
    if (drillkit::fuzz::NamesAFile(document)) return 0;
    drillkit::sim::ScenarioFromJson(document, "fuzz.json");
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
