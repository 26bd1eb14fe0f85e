#pragma once

#include <optional>
#include <string>
#include <vector>

#include "identification/actuator_fit.h"

namespace drillkit::pipeline {

// The actuators identified from the logs' step tests (section 6.2): for each, the fit from
// the log with the most steps.
struct IdentifiedActuators {
  std::optional<identification::ActuatorFit> rotary, feed;
  // Each log's reason where it gave no dynamics series or no fit ("LOG: ...").
  std::vector<std::string> messages;
};

// Depth-indexed logs are passed over (they have no time). `assumed_feed_delay_s` is the feed
// delay taken where the feed set-point was not recorded (the base model's); NaN: none.
// Prints nothing; a log that cannot be read throws its reader's drillkit::InputError.
IdentifiedActuators IdentifyActuators(const std::vector<std::string>& logs,
                                      const std::string& map_path,
                                      double assumed_feed_delay_s);

}  // namespace drillkit::pipeline
