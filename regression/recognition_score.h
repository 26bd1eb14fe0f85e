#pragma once

#include <array>
#include <string>

#include "model/strata.h"
#include "regression/recognition.h"

namespace drillkit::regression {

// How a recognised column compares with a known one (a synthetic column's truth, or a cored
// hole's log), by the measures of docs/recognition.md. A truth layer of a rock the model
// lacks (any id not among the recognition's states) is right where it is called unknown.
struct RecognitionScore {
  int interfaces = 0;        // the truth's interfaces inside the recognised span
  int interfaces_found = 0;  // with a recognised interface within one interval
  double depth_ft = 0.0;     // depth both columns cover
  double depth_right_ft = 0.0;
  double foreign_depth_ft = 0.0;  // depth of rocks the model lacks
  double foreign_flagged_ft = 0.0;
  // Reliability: intervals by the posterior of their most probable state, in tenths
  // ([0, 0.1), ..., [0.9, 1]); how many, and how many of them right (the truth's rock over
  // most of the interval).
  std::array<int, 10> given{};
  std::array<int, 10> right{};
  std::array<double, 10> probability_sum{};

  void Add(const RecognitionScore& other);
};

RecognitionScore ScoreRecognition(const Recognition& recognition,
                                  const model::Strata& truth,
                                  double interval_ft);

}  // namespace drillkit::regression
