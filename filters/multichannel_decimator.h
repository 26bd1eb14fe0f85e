#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "filters/resampler.h"

namespace drillkit::filters {

// Several channels of one recording, each through its own resampler (anti-alias filter and
// decimation), block by block: what both the 10 Hz analysis series (section 5.1) and the
// 200 Hz dynamics series (section 6.2) are made by. Each filter starts in its steady state at
// its channel's first known sample (0 when the first block has none), and an unknown
// (non-finite) sample is fed as the channel's last known value, so that a gap does not stay
// in a recursive filter's state for ever; the caller marks the outputs a gap reaches.
class MultichannelDecimator {
 public:
  // resamplers[i] takes column columns[i] of each block.
  MultichannelDecimator(std::vector<std::size_t> columns,
                        std::vector<std::unique_ptr<Resampler>> resamplers);

  // Appends channel i's outputs that `block` completes to out[i].
  void ProcessBlock(const std::vector<std::vector<double>>& block,
                    std::vector<std::vector<double>>& out);
  // Appends the outputs still held back (Resampler::Flush).
  void Flush(std::vector<std::vector<double>>& out);

  const std::vector<std::size_t>& columns() const { return columns_; }

 private:
  std::vector<std::size_t> columns_;
  std::vector<std::unique_ptr<Resampler>> resamplers_;
  std::vector<double> held_;
  bool started_ = false;
  std::vector<double> input_;
};

}  // namespace drillkit::filters
