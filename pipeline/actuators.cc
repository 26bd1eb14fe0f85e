#include "pipeline/actuators.h"

#include "acquisition/channel_map.h"
#include "core/error.h"

namespace drillkit::pipeline {

IdentifiedActuators IdentifyActuators(const std::vector<std::string>& logs,
                                      const std::string& map_path,
                                      double assumed_feed_delay_s) {
  IdentifiedActuators a;
  for (const std::string& log : logs) {
    const std::string map = acquisition::ResolveChannelMap(log, map_path);
    if (acquisition::ReadChannelMap(map).csv.index == acquisition::CsvLayout::Index::kDepth)
      continue;
    identification::DynamicsSeries series;
    try {
      series = identification::DeriveDynamicsSeries(log, map);
    } catch (const InputError& e) {
      a.messages.push_back(std::string(e.what()) + " (no dynamics series, no actuator fit)");
      continue;
    }
    try {
      auto fit = identification::FitRotaryActuator(series);
      if (!a.rotary || fit.steps > a.rotary->steps) a.rotary = fit;
    } catch (const NoResultError& e) {
      a.messages.push_back(log + ": rotary actuator not fitted: " + e.what());
    }
    try {
      auto fit = identification::FitFeedActuator(series, assumed_feed_delay_s);
      if (!a.feed || fit.steps > a.feed->steps) a.feed = fit;
    } catch (const NoResultError& e) {
      a.messages.push_back(log + ": feed actuator not fitted: " + e.what());
    }
  }
  return a;
}

}  // namespace drillkit::pipeline
