#pragma once

#include <set>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "pipeline/actuators.h"
#include "pipeline/observe_logs.h"
#include "regression/rock_fits.h"

namespace drillkit::pipeline {

// How the model is made from the fits, and what it was made from (its provenance).
struct ModelBuildSettings {
  bool smearing = false;  // K times Duan's smearing factor (mean, not median, R)
  // The fit settings the provenance notes record.
  double outlier_sigma = 3.0;
  bool discard_buried_inserts = false;
  std::string base_path;               // the base model's file, for the provenance notes
  std::vector<std::string> inputs;     // every file the model came from, hashed into provenance
  std::string output_path;             // the file to be written, for the messages
  std::set<std::string> strata_rocks;  // every rock the strata name (with logs)

  // Throws drillkit::Error naming the first setting out of range.
  void Validate() const;
};

// The model built, and what became of the table's rocks: those written with their
// penetration-rate law alone, and those not written, each with why.
struct FittedModel {
  model::DrillModel model;
  std::vector<std::string> from_base;  // what the base gave, not the logs ("rock x", "rig")
  std::vector<std::string> rate_only;
  std::vector<std::string> not_written;
};

// The base model with what the logs determined in its place: each rock's laws (eqs 5.2,
// 5.7, table 5.4), the friction line (eq 5.9), the droop (eq 6.3) and the actuators (eqs
// 6.2, 6.4). A base whose laws are in another W keeps none of its rocks. Throws
// drillkit::NoResultError when no rock has a penetration-rate law, fitted or from the base.
FittedModel BuildModel(const model::DrillModel& base,
                       const regression::SteadyStateFits& fits,
                       const ObservedLogs& observed,
                       const IdentifiedActuators& actuators,
                       const ModelBuildSettings& settings);

}  // namespace drillkit::pipeline
