#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "pipeline/actuators.h"
#include "regression/friction.h"
#include "regression/observation_table.h"

namespace drillkit::pipeline {

// How the logs become observations: per test state (the thesis's protocol) or per depth
// interval of on-bottom samples (production logs; depth-indexed logs always so).
struct ObservingSettings {
  bool by_depth = false;
  double interval_ft = 1.0;
  std::string interval_text = "1 ft";  // as the user gave it, for the messages

  // Throws drillkit::InputError naming `where` for an interval that is not a positive length.
  void Validate(const std::string& where) const;
};

// A friction line of eq 5.9 and where it came from ("model.json"), for the messages.
struct KnownFriction {
  model::RotationFriction line;
  std::string source;
};

struct ObserveRequest {
  std::vector<std::string> logs;
  std::string map_path;  // empty: each log's sidecar
  ObservingSettings observing;
  // The friction line to use; none: fit it to the logs' states with the bit turning in air.
  std::optional<KnownFriction> friction;
  // Where no line can be fitted from the logs (no state with the bit turning in air): this
  // one, said so; none: dist_psi left empty, said so.
  std::optional<KnownFriction> fallback_friction;
  // Also make each time-indexed log's 200 Hz dynamics series in the same pass (for
  // IdentifyActuators), so that the log is read once.
  bool dynamics = false;
};

struct ObservedLogs {
  regression::ObservationTable table;
  std::optional<model::RotationFriction> friction;      // the line used, if any
  std::optional<regression::FrictionFit> friction_fit;  // when fitted from the logs
  std::optional<model::Hydraulics> hydraulics;          // the depth logs' maps' rig hydraulics
  std::vector<LogDynamics> dynamics;  // with ObserveRequest::dynamics: each time-indexed log's
  // What was found, one line each, in order: the friction line and its source, each log's
  // count of states or intervals, the readers' warnings ("LOG: warning: ...").
  std::vector<std::string> messages;
};

// Logs to observations, as `drillkit observe` and `drillkit fit` make them (section 5.1 to
// 5.2): time-indexed logs through the signal chain into test states (or depth intervals),
// depth-indexed logs by depth interval, P_dist from the friction line (eq 5.9). Prints
// nothing. Throws drillkit::InputError when logs of different W quantities or different rig
// hydraulics are mixed, and the readers' errors for a log that cannot be read.
ObservedLogs ObserveLogs(const ObserveRequest& request, const model::Strata& strata);

}  // namespace drillkit::pipeline
