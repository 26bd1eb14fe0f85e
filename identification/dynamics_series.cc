#include "identification/dynamics_series.h"

#include <cmath>

#include "core/error.h"
#include "core/number_format.h"
#include "filters/decimator.h"
#include "filters/iir.h"

namespace drillkit::identification {

DynamicsSeriesBuilder::DynamicsSeriesBuilder(const acquisition::RecordingReader& reader,
                                             const std::string& map_path) {
  using acquisition::Quantity;
  for (const Quantity q : {Quantity::kRotarySpeed, Quantity::kFeedPressure}) {
    reader.map().Require(q, "the dynamics series", map_path);
  }
  const acquisition::SourceInfo& info = reader.info();
  const double fs = info.sample_rate_hz;
  const int factor = static_cast<int>(std::lround(fs / 200.0));
  if (info.depth_indexed || factor < 2 || std::abs(fs - 200.0 * factor) > 1e-6 * fs) {
    throw InputError(info.path, "sample rate",
                     "expected a whole multiple (2 or more) of the 200 Hz dynamics series, got " +
                         Significant(fs) + " Hz");
  }
  series_.filters = "4th-order Butterworth low-pass at 50 Hz at " +
                    std::to_string(std::lround(fs)) + " Hz, decimated by " +
                    std::to_string(factor) + " to 200 Hz (section 6.2)";
  const auto sos = filters::DynamicsPreset(fs);
  std::vector<std::size_t> columns;
  std::vector<std::unique_ptr<filters::Resampler>> decimators;
  using Column = std::vector<double> DynamicsSeries::*;
  for (const auto& [q, out] : std::initializer_list<std::pair<Quantity, Column>>{
           {Quantity::kRotarySpeed, &DynamicsSeries::rpm},
           {Quantity::kFeedPressure, &DynamicsSeries::feed_psi},
           {Quantity::kRotarySpeedSetpoint, &DynamicsSeries::rpm_setpoint},
           {Quantity::kFeedSetpoint, &DynamicsSeries::feed_setpoint_psi}}) {
    if (const auto channel = reader.ChannelOf(q)) {
      columns.push_back(*channel);
      decimators.push_back(std::make_unique<filters::Decimator>(factor, sos, fs));
      outputs_.push_back(out);
    }
  }
  decimator_ = std::make_unique<filters::MultichannelDecimator>(columns, std::move(decimators));
  decimated_.resize(columns.size());
}

void DynamicsSeriesBuilder::Add(const acquisition::Block& block) {
  decimator_->ProcessBlock(block.channels, decimated_);
}

DynamicsSeries DynamicsSeriesBuilder::Finish() {
  decimator_->Flush(decimated_);
  for (std::size_t i = 0; i < outputs_.size(); ++i) series_.*outputs_[i] = std::move(decimated_[i]);
  return std::move(series_);
}

DynamicsSeries DeriveDynamicsSeries(const std::string& path, const std::string& map_path) {
  acquisition::ReaderOptions options;
  options.watch_health = false;
  acquisition::RecordingReader reader(path, acquisition::ReadChannelMap(map_path), map_path, {},
                                      "the dynamics series", options);
  DynamicsSeriesBuilder builder(reader, map_path);
  acquisition::Block block;
  while (reader.Next(block)) builder.Add(block);
  return builder.Finish();
}

}  // namespace drillkit::identification
