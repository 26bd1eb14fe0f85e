// Any input either reads as a drill model or is refused with a drillkit::InputError; a
// model that reads writes back to the same model.
#include <cstdlib>

#include "core/error.h"
#include "core/json_reader.h"
#include "model/model_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto document = drillkit::ParseJson(drillkit::fuzz::Text(data, size), "fuzz.json");
    const auto model = drillkit::model::ModelFromJson(document, "fuzz.json");
    const auto written = drillkit::model::ModelToJson(model);
    if (drillkit::model::ModelToJson(drillkit::model::ModelFromJson(written, "again")) != written) {
      std::abort();
    }
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
