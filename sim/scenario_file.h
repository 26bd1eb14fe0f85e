#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sim/simulation.h"

namespace drillkit::sim {

// `drillkit.scenario/1` (docs/formats.md). `strata` is inline or a path relative to the
// scenario file's folder. Errors are drillkit::InputError naming the file and JSON path.
Scenario ScenarioFromJson(const nlohmann::json& document, const std::string& file);
Scenario ReadScenarioFile(const std::string& path);

// Reads a scenario and checks it against `model` (every rock of its strata known, settings
// valid) so that a bad scenario fails before any output is written.
Scenario ReadScenarioForModel(const std::string& path, const model::DrillModel& model);

}  // namespace drillkit::sim
