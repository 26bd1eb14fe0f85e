#pragma once

#include <optional>
#include <string_view>

namespace drillkit::acquisition {

// Seconds since 1970-01-01T00:00:00Z of a timestamp as loggers write them:
//   ISO 8601 "2024-06-11T10:08:49Z", "2024-06-11 10:08:49.25", "2024-06-11T10:08:49+02:00",
//   fields unpadded or zero-led ("02024-11-5T10:09:37", seen in CME rig exports), and
//   day-first "03.11.2023 12:30:56". No zone means UTC. Empty when it is none of these.
std::optional<double> ParseTimestamp(std::string_view text);

}  // namespace drillkit::acquisition
