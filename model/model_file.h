#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/json_reader.h"
#include "model/drill_model.h"

namespace drillkit::model {

// The coefficient file `drillkit.model/1` (docs/formats.md). Reading validates every value
// and throws drillkit::InputError naming `file`, the JSON path and what was expected: an
// unknown schema or major version, a missing required key, a wrong type, a non-finite
// number, K or a not positive, a negative delay, a time constant or wn not positive, zeta
// outside (0, 5], an unknown key.
DrillModel ModelFromJson(const nlohmann::json& document, const std::string& file);
DrillModel ReadModelFile(const std::string& path);
// A rig's `hydraulics` object (a model's rig, a channel map's rig): feed_area_in2 and
// torque_ft_lbf_per_psi, both > 0.
Hydraulics ReadHydraulics(const JsonNode& node);
nlohmann::json HydraulicsToJson(const Hydraulics& hydraulics);

// Writes every field, so ModelFromJson(ModelToJson(m)) == m.
nlohmann::json ModelToJson(const DrillModel& model);
// Atomic: nothing is left at `path` unless the whole file was written.
void WriteModelFile(const std::string& path, const DrillModel& model);

}  // namespace drillkit::model
