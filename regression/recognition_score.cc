#include "regression/recognition_score.h"

#include <algorithm>
#include <cmath>

namespace drillkit::regression {
namespace {

bool Known(const Recognition& r, const std::string& rock) {
  return std::find(r.states.begin(), r.states.end() - 1, rock) != r.states.end() - 1;
}

// Whether the recognised `called` is right for the truth's `rock`.
bool Right(const Recognition& r, const std::string& rock, const std::string& called) {
  return Known(r, rock) ? called == rock : called == kUnknownRock;
}

// The truth's rock over most of [from, to).
const std::string& MostOf(const model::Strata& truth, double from_ft, double to_ft) {
  const model::Layer* best = &truth.LayerAt(from_ft);
  double best_ft = 0.0;
  for (const model::Layer& layer : truth.layers()) {
    const double overlap = std::min(to_ft, layer.bottom_ft) - std::max(from_ft, layer.top_ft);
    if (overlap > best_ft) {
      best_ft = overlap;
      best = &layer;
    }
  }
  return best->rock_id;
}

}  // namespace

void RecognitionScore::Add(const RecognitionScore& o) {
  interfaces += o.interfaces;
  interfaces_found += o.interfaces_found;
  depth_ft += o.depth_ft;
  depth_right_ft += o.depth_right_ft;
  foreign_depth_ft += o.foreign_depth_ft;
  foreign_flagged_ft += o.foreign_flagged_ft;
  for (std::size_t b = 0; b < given.size(); ++b) {
    given[b] += o.given[b];
    right[b] += o.right[b];
    probability_sum[b] += o.probability_sum[b];
  }
}

RecognitionScore ScoreRecognition(const Recognition& recognition,
                                  const model::Strata& truth,
                                  double interval_ft) {
  RecognitionScore s;
  if (recognition.layers.empty()) return s;
  const double top_ft = std::max(truth.top_ft(), recognition.layers.front().top_ft);
  const double bottom_ft = std::min(truth.bottom_ft(), recognition.layers.back().bottom_ft);
  for (std::size_t l = 1; l < truth.layers().size(); ++l) {
    const double depth_ft = truth.layers()[l].top_ft;
    if (depth_ft <= top_ft || depth_ft >= bottom_ft) continue;
    ++s.interfaces;
    for (std::size_t k = 1; k < recognition.layers.size(); ++k) {
      if (std::abs(recognition.layers[k].top_ft - depth_ft) <= interval_ft) {
        ++s.interfaces_found;
        break;
      }
    }
  }
  for (const model::Layer& t : truth.layers()) {
    for (const RecognizedLayer& r : recognition.layers) {
      const double overlap =
          std::min({t.bottom_ft, r.bottom_ft, bottom_ft}) - std::max({t.top_ft, r.top_ft, top_ft});
      if (overlap <= 0.0) continue;
      s.depth_ft += overlap;
      if (Right(recognition, t.rock_id, r.rock)) s.depth_right_ft += overlap;
      if (!Known(recognition, t.rock_id)) {
        s.foreign_depth_ft += overlap;
        if (r.rock == kUnknownRock) s.foreign_flagged_ft += overlap;
      }
    }
  }
  for (const RecognizedInterval& i : recognition.intervals) {
    const double from_ft = std::max(i.from_ft, top_ft);
    const double to_ft = std::min(i.to_ft, bottom_ft);
    if (to_ft <= from_ft) continue;
    const double p = i.posterior[static_cast<std::size_t>(i.best)];
    const auto bin = static_cast<std::size_t>(std::clamp(static_cast<int>(p * 10.0), 0, 9));
    ++s.given[bin];
    s.probability_sum[bin] += p;
    if (Right(recognition, MostOf(truth, from_ft, to_ft),
              recognition.states[static_cast<std::size_t>(i.best)])) {
      ++s.right[bin];
    }
  }
  return s;
}

}  // namespace drillkit::regression
