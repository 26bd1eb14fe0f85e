#pragma once

#include <optional>
#include <string>
#include <vector>

#include "identification/actuator_fit.h"
#include "model/drill_model.h"
#include "regression/observation_table.h"
#include "regression/rock_fits.h"

namespace drillkit::pipeline {

// One actuator of the report's step log: its fit, or why there is none.
struct ReportedActuator {
  std::string name;  // "rotary" or "feed"
  std::optional<identification::ActuatorFit> fit;
  std::string not_fitted;
};

struct ActuatorReportData {
  std::string log;
  std::string filters;  // the dynamics series' filters, as applied
  std::vector<ReportedActuator> actuators;
};

// What `drillkit report` shows: the model; with observations, their re-fit (intervals,
// discards, chapter 3's forms) with the model's longest insert; with a step log, its
// actuators fitted from its dynamics series (section 6.2; the feed delay fitted, never
// assumed). Throws the readers' InputErrors.
struct ReportData {
  model::DrillModel model;
  std::optional<regression::ObservationTable> table;
  regression::SteadyStateFits fits;  // empty without observations
  std::optional<ActuatorReportData> actuators;
};
ReportData GatherReportData(const std::string& model_path,
                            const std::string& observations_path,
                            const std::string& actuator_log);

}  // namespace drillkit::pipeline
