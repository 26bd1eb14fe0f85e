// Any input either reads as a channel map or is refused with a drillkit::InputError; no
// other exception, crash or sanitizer report.
#include "acquisition/channel_map.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto document = drillkit::ParseJson(drillkit::fuzz::Text(data, size), "fuzz.json");
    const auto map = drillkit::acquisition::ChannelMapFromJson(document, "fuzz.json");
    drillkit::acquisition::ChannelMapFromJson(drillkit::acquisition::ChannelMapToJson(map),
                                              "again");
  } catch (const drillkit::InputError&) {
  }
  return 0;
}
