#pragma once

#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "regression/friction.h"
#include "regression/observation_table.h"

namespace drillkit::cli {

// Logs to observations, as `drillkit observe` and `drillkit fit` make them: time-indexed
// logs through the signal chain of section 5.1 into test states (or depth intervals),
// depth-indexed logs by depth interval; P_dist from the friction line of
// `friction_model_path`, or fitted to the logs' states with the bit turning in air. Says
// what it found on stdout.
// --by state|depth and --interval LENGTH [UNIT], as observe and fit take them.
struct ObservingChoice {
  bool by_depth = false;
  double interval_ft = 1.0;
  std::string interval_text = "1 ft";  // as the user gave it, for what is printed
};

struct LogObservationRequest {
  std::vector<std::string> logs;
  std::string map_path;             // empty: each log's sidecar
  std::string friction_model_path;  // empty: fit the friction line from the logs
  ObservingChoice observing;
  // Where no line can be fitted from the logs (no state with the bit turning in air): this
  // model's, said so; empty: none.
  std::string fallback_friction_model_path;
};

struct LoggedObservations {
  regression::ObservationTable table;
  std::optional<model::RotationFriction> friction;      // the line used, if any
  std::optional<regression::FrictionFit> friction_fit;  // when fitted from the logs
  std::optional<model::Hydraulics> hydraulics;          // the depth logs' maps' rig hydraulics
};

// Throws drillkit::InputError when logs of different W quantities are mixed.
LoggedObservations ObserveLogs(const LogObservationRequest& request, const model::Strata& strata);

}  // namespace drillkit::cli
