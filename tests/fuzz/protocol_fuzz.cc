// Any input either reads as a synth protocol or is refused with a drillkit::InputError.
#include "core/error.h"
#include "core/json_reader.h"
#include "sim/protocol.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto document = drillkit::ParseJson(drillkit::fuzz::Text(data, size), "fuzz.json");
    drillkit::sim::ProtocolFromJson(document, "fuzz.json");
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
