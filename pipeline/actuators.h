#pragma once

#include <optional>
#include <string>
#include <vector>

#include "identification/actuator_fit.h"

namespace drillkit::pipeline {

// A log's 200 Hz dynamics series (section 6.2), or why it has none.
struct LogDynamics {
  std::string log;
  std::optional<identification::DynamicsSeries> series;
  std::string none;  // the reason there is no series ("LOG: sample rate: expected ...")
};

// Each time-indexed log's dynamics series, read for it alone (ObserveLogs with `dynamics`
// makes them in the pass that reads the analysis series). Depth-indexed logs are passed
// over (they have no time); a log that cannot be read throws its reader's InputError.
std::vector<LogDynamics> DeriveDynamics(const std::vector<std::string>& logs,
                                        const std::string& map_path);

// The actuators identified from the logs' step tests: for each, the fit from the log with
// the most steps.
struct IdentifiedActuators {
  std::optional<identification::ActuatorFit> rotary, feed;
  // Each log's reason where it gave no dynamics series or no fit ("LOG: ...").
  std::vector<std::string> messages;
};

// `assumed_feed_delay_s` is the feed delay taken where the feed set-point was not recorded
// (the base model's); NaN: none. Prints nothing.
IdentifiedActuators IdentifyActuators(const std::vector<LogDynamics>& logs,
                                      double assumed_feed_delay_s);

}  // namespace drillkit::pipeline
