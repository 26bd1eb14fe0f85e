#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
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

// One hole on a bench's map: where its collar is, the rock recognised over most of its depth
// (batch's recognize step) and its drillability index.
struct MapHole {
  std::string hole;
  double east_ft = 0.0, north_ft = 0.0;
  std::string rock;         // "" without a recognised column
  double rock_share = 0.0;  // of the recognised depth
  // (R / 5N) / (W / 1000) in in/rev per kpsi (docs/recognition.md), the depth-weighted mean
  // over the hole's observations with W, N and R positive; NaN without any in feed pressure.
  double drillability_in_per_rev_per_kpsi = 0.0;
};

// The holes of one bench whose collars the manifest places, in drilling order.
struct BenchMap {
  std::string bench;
  std::vector<MapHole> holes;
};

struct FleetTrack {
  std::vector<BitTrack> bits;
  std::vector<BenchMap> benches;
  // Holes not tracked, each with why (no observations: the batch's observe step has not run
  // or failed), a hole's rock with too few observations, and rocks the model lacks.
  std::vector<std::string> skipped;
};

// What track reads of a hole: its observations, or none and why (its observe step has not
// run, or failed), and its rock column where batch's recognize step ran.
struct HoleData {
  std::optional<regression::ObservationTable> observations;
  std::string missing;
  std::optional<model::Strata> recognized;
};
using HoleSource = std::function<HoleData(const Hole&)>;

// What batch's steps wrote into its folders: OUT/HOLE/observations.csv and
// OUT/HOLE/recognized.strata.json. Throws drillkit::InputError naming a file that cannot be
// read.
HoleSource HolesInFolders(const std::string& output_dir);

// `drillkit track`: each hole's observations per rock, ln K per hole with the model's
// exponents (eq 5.2), followed through each rig and bit's holes in drilling order (the order
// of `holes`; regression::TrackLnK); and the map of each bench whose holes have collar
// coordinates.
FleetTrack TrackFleet(const std::vector<Hole>& holes,
                      const HoleSource& source,
                      const model::DrillModel& model,
                      const regression::TrackSettings& settings);

// `drillkit.track/1` (docs/formats.md).
nlohmann::json FleetTrackJson(const FleetTrack& track, const regression::TrackSettings& settings);

// One row per rig, bit, rock and hole.
void WriteFleetTrackCsv(const FleetTrack& track, std::ostream& out);

}  // namespace drillkit::pipeline
