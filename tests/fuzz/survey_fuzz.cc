// Any bytes as a text log without a map: the survey reads it or throws a drillkit::InputError,
// and a map drafted from it is always one the channel-map reader accepts.
#include <nlohmann/json.hpp>

#include "acquisition/channel_map.h"
#include "acquisition/survey.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const drillkit::fuzz::InputFile file(data, size, ".csv");
  drillkit::acquisition::ChannelMap map;
  try {
    map =
        drillkit::acquisition::DraftChannelMap(drillkit::acquisition::SurveyRecording(file.path()));
  } catch (const drillkit::InputError&) {
    return 0;
  }
  // Not caught: a drafted map the reader refuses is a defect of the draft.
  drillkit::acquisition::ChannelMapFromJson(
      nlohmann::json::parse(drillkit::acquisition::ChannelMapText(map)), "drafted");
  return 0;
}
