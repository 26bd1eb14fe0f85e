#include "filters/multichannel_decimator.h"

#include <algorithm>
#include <cmath>

namespace drillkit::filters {

MultichannelDecimator::MultichannelDecimator(std::vector<std::size_t> columns,
                                             std::vector<std::unique_ptr<Resampler>> resamplers)
    : columns_(std::move(columns)),
      resamplers_(std::move(resamplers)),
      held_(columns_.size(), 0.0) {}

void MultichannelDecimator::ProcessBlock(const std::vector<std::vector<double>>& block,
                                         std::vector<std::vector<double>>& out) {
  out.resize(columns_.size());
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const std::vector<double>& samples = block[columns_[i]];
    if (!started_) {
      const auto first =
          std::find_if(samples.begin(), samples.end(), [](double v) { return std::isfinite(v); });
      held_[i] = first == samples.end() ? 0.0 : *first;
      resamplers_[i]->SetSteadyState(held_[i]);
    }
    input_.assign(samples.begin(), samples.end());
    for (double& v : input_) {
      if (std::isfinite(v))
        held_[i] = v;
      else
        v = held_[i];
    }
    resamplers_[i]->ProcessBlock(input_, out[i]);
  }
  started_ = true;
}

void MultichannelDecimator::Flush(std::vector<std::vector<double>>& out) {
  out.resize(columns_.size());
  for (std::size_t i = 0; i < columns_.size(); ++i) resamplers_[i]->Flush(out[i]);
}

}  // namespace drillkit::filters
