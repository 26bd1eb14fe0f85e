#include "pipeline/actuators.h"

#include "acquisition/channel_map.h"
#include "acquisition/sources.h"
#include "core/error.h"

namespace drillkit::pipeline {

std::vector<LogDynamics> DeriveDynamics(const std::vector<std::string>& logs,
                                        const std::string& map_path) {
  std::vector<LogDynamics> out;
  for (const std::string& log : logs) {
    const std::string map = acquisition::ResolveChannelMap(log, map_path);
    if (acquisition::ReadChannelMap(map).csv.index == acquisition::CsvLayout::Index::kDepth)
      continue;
    LogDynamics d{log, std::nullopt, ""};
    try {
      d.series = identification::DeriveDynamicsSeries(log, map);
    } catch (const InputError& e) {
      d.none = e.what();
    }
    out.push_back(std::move(d));
  }
  return out;
}

IdentifiedActuators IdentifyActuators(const std::vector<LogDynamics>& logs,
                                      double assumed_feed_delay_s) {
  IdentifiedActuators a;
  for (const LogDynamics& d : logs) {
    if (!d.series) {
      a.messages.push_back(d.none + " (no dynamics series, no actuator fit)");
      continue;
    }
    try {
      auto fit = identification::FitRotaryActuator(*d.series);
      if (!a.rotary || fit.steps > a.rotary->steps) a.rotary = fit;
    } catch (const NoResultError& e) {
      a.messages.push_back(d.log + ": rotary actuator not fitted: " + e.what());
    }
    try {
      auto fit = identification::FitFeedActuator(*d.series, assumed_feed_delay_s);
      if (!a.feed || fit.steps > a.feed->steps) a.feed = fit;
    } catch (const NoResultError& e) {
      a.messages.push_back(d.log + ": feed actuator not fitted: " + e.what());
    }
  }
  return a;
}

}  // namespace drillkit::pipeline
