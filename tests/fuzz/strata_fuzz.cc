// Any input either reads as a strata column or is refused with a drillkit::InputError.
#include "core/error.h"
#include "core/json_reader.h"
#include "model/strata.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto document = drillkit::ParseJson(drillkit::fuzz::Text(data, size), "fuzz.json");
    const auto strata = drillkit::model::StrataFromJson(document, "fuzz.json");
    strata.LayerAt(0.5 * (strata.top_ft() + strata.bottom_ft()));
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
