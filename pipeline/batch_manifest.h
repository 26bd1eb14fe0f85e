#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/json_reader.h"

namespace drillkit::pipeline {

// One hole of a fleet: its log, the map and strata it is read with, and the rig and bit that
// drilled it (for `drillkit track`: holes of one rig and bit, in the manifest's order, are
// one bit's life).
struct Hole {
  std::string id;  // its output folder: the log's name without extension (AssignHoleIds)
  std::string log, channels, strata;
  std::string rig, bit;  // "" where the manifest does not say
  // Where the hole is: its bench and its collar's coordinates (east and north of the mine's
  // grid origin), for the bench maps of `drillkit track`; "" or none where not said.
  std::string bench;
  std::optional<double> collar_east_ft, collar_north_ft;
};

// `drillkit.batch/1` (docs/formats.md, "Batch manifest").
struct Manifest {
  std::vector<Hole> holes;       // in drilling order
  std::vector<std::string> run;  // observe, fit, validate, recognize, in the manifest's order
  // The base for fit, the model for validate without fit, the laws recognize scores.
  std::string model;
  std::string output_dir;
  // How the observe step averages: per test state, or per depth interval of on-bottom
  // samples (production holes, "observe_by": "depth").
  bool observe_by_depth = false;
  double interval_ft = 1.0;
};

// A file or folder name made of letters, digits, '_', '-' and '.', never hidden, "." or "..".
std::string SafeName(const std::string& text);

// The steps a manifest or --run names: observe, fit, validate, recognize. Throws
// drillkit::InputError naming `where` (or --run without it) for any other.
std::string BatchStep(const std::string& name, const JsonNode* where);

// A manifest's document read from `path` (paths in it relative to its folder), with each
// hole's output folder assigned. Throws drillkit::InputError naming `path` and the place.
Manifest ManifestFromJson(const nlohmann::json& json, const std::string& path);

}  // namespace drillkit::pipeline
