#include "pipeline/report_data.h"

#include <cmath>

#include "acquisition/channel_map.h"
#include "core/error.h"
#include "model/model_file.h"

namespace drillkit::pipeline {

ReportData GatherReportData(const std::string& model_path,
                            const std::string& observations_path,
                            const std::string& actuator_log) {
  ReportData data{model::ReadModelFile(model_path), std::nullopt, {}, std::nullopt};
  if (!observations_path.empty()) {
    data.table = regression::ReadObservationsCsv(observations_path);
    regression::FitSettings settings;
    settings.longest_insert_in = data.model.rig.longest_insert_in;
    data.fits = regression::FitSteadyState(*data.table, settings);
  }
  if (!actuator_log.empty()) {
    const identification::DynamicsSeries series = identification::DeriveDynamicsSeries(
        actuator_log, acquisition::ResolveChannelMap(actuator_log, ""));
    ActuatorReportData a{actuator_log, series.filters, {}};
    for (const bool rotary : {true, false}) {
      ReportedActuator r{rotary ? "rotary" : "feed", std::nullopt, ""};
      try {
        r.fit = rotary ? identification::FitRotaryActuator(series)
                       : identification::FitFeedActuator(series, std::nan(""));
      } catch (const NoResultError& e) {
        r.not_fitted = e.what();
      }
      a.actuators.push_back(std::move(r));
    }
    data.actuators = std::move(a);
  }
  return data;
}

}  // namespace drillkit::pipeline
