#pragma once

#include <cstdint>
#include <string>

#include "model/drill_model.h"
#include "model/strata.h"

namespace drillkit::sim {

// A random stratigraphic column to synthesise a production hole through, for testing rock
// recognition against a known answer.
struct RandomColumnSettings {
  int min_layers = 3;
  int max_layers = 8;
  double min_thickness_ft = 0.3;
  double max_thickness_ft = 10.0;  // thickness uniform in [min, max]
  double top_ft = 0.0;
  // The chance that one layer of the column (never the first) is a rock the model lacks.
  double foreign_share = 0.3;
  // Rock varies from layer to layer: each layer's K and a (and Warren's K1, K2) are the
  // rock's times exp(e), e normal with this standard deviation in ln units, drawn per law.
  double layer_sd_ln = 0.05;
  std::uint64_t seed = 1;

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// The id the truth column gives the layer of a rock the model lacks.
inline constexpr const char* kForeignRockId = "foreign_rock";

struct RandomColumn {
  // The column as recognition should find it: the model's rock ids, and kForeignRockId.
  model::Strata truth;
  // What the plant drills: each layer its own rock ("sandy_shale_l2"), holding the laws of the
  // rock it was drawn from with the layer's variation, and the model's friction, actuators and
  // rig.
  model::DrillModel plant_model;
  model::Strata plant_strata;
};

// Layers drawn uniformly from the model's rocks, no two neighbours the same rock. The rock the
// model lacks has the laws of the model's slowest rock (the lowest R at 1200 psi and
// 80 rev/min) with K halved and a raised by 30 %: a rock harder than any the model knows.
// Throws drillkit::Error when the model has fewer than two rocks or a rock without its
// disturbance-pressure law.
RandomColumn DrawRandomColumn(const model::DrillModel& model, const RandomColumnSettings& settings);

// A neighbouring hole's column through the same rock: `column` with each interface moved by a
// normal draw of `sd_ft` (seeded; kept 0.05 ft inside its layers) and given that spread as its
// top_sd_ft, as `recognize` over a bench writes the column for the next hole.
model::Strata NeighbourColumn(const model::Strata& column, double sd_ft, std::uint64_t seed);

}  // namespace drillkit::sim
