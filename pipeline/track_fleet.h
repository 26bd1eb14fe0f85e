#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "pipeline/batch_manifest.h"
#include "regression/observation_table.h"
#include "regression/track.h"

namespace drillkit::pipeline {

// One rock's K over one bit's holes.
struct RockTrack {
  std::string rock;
  std::vector<regression::TrackPoint> points;
  std::vector<std::string> alarms;  // the holes where the wear alarm went off
};

// The holes one rig drilled with one bit, in drilling order (the manifest's).
struct BitTrack {
  std::string rig, bit;
  std::vector<std::string> holes;
  std::vector<RockTrack> rocks;
};

struct FleetTrack {
  std::vector<BitTrack> bits;
  // Holes not tracked, each with why (no observations: the batch's observe step has not run
  // or failed), a hole's rock with too few observations, and rocks the model lacks.
  std::vector<std::string> skipped;
};

// A hole's observations, or none and why (its observe step has not run, or failed).
struct HoleObservations {
  std::optional<regression::ObservationTable> table;
  std::string missing;
};
using ObservationSource = std::function<HoleObservations(const Hole&)>;

// The observations batch's observe step wrote into its folders, OUT/HOLE/observations.csv.
// Throws drillkit::InputError naming a file that cannot be read.
ObservationSource ObservationsInFolders(const std::string& output_dir);

// `drillkit track`: each hole's observations per rock, ln K per hole with the model's
// exponents (eq 5.2), followed through each rig and bit's holes in drilling order (the order
// of `holes`; regression::TrackLnK).
FleetTrack TrackFleet(const std::vector<Hole>& holes,
                      const ObservationSource& observations,
                      const model::DrillModel& model,
                      const regression::TrackSettings& settings);

// `drillkit.track/1` (docs/formats.md).
nlohmann::json FleetTrackJson(const FleetTrack& track, const regression::TrackSettings& settings);

// One row per rig, bit, rock and hole.
void WriteFleetTrackCsv(const FleetTrack& track, std::ostream& out);

}  // namespace drillkit::pipeline
