#include "identification/dynamics_series.h"

#include <cmath>
#include <memory>

#include "acquisition/recording.h"
#include "core/error.h"
#include "core/number_format.h"
#include "filters/decimator.h"
#include "filters/iir.h"
#include "filters/multichannel_decimator.h"

namespace drillkit::identification {

DynamicsSeries DeriveDynamicsSeries(const std::string& path, const std::string& map_path) {
  using acquisition::Quantity;
  acquisition::ReaderOptions options;
  options.watch_health = false;
  acquisition::RecordingReader reader(path, acquisition::ReadChannelMap(map_path), map_path,
                                      {Quantity::kRotarySpeed, Quantity::kFeedPressure},
                                      "the dynamics series", options);
  const double fs = reader.info().sample_rate_hz;
  const int factor = static_cast<int>(std::lround(fs / 200.0));
  if (reader.info().depth_indexed || factor < 2 || std::abs(fs - 200.0 * factor) > 1e-6 * fs) {
    throw InputError(path, "sample rate",
                     "expected a whole multiple (2 or more) of the 200 Hz dynamics series, got " +
                         Significant(fs) + " Hz");
  }
  DynamicsSeries series;
  series.filters = "4th-order Butterworth low-pass at 50 Hz at " + std::to_string(std::lround(fs)) +
                   " Hz, decimated by " + std::to_string(factor) + " to 200 Hz (section 6.2)";
  const auto sos = filters::DynamicsPreset(fs);
  std::vector<std::size_t> columns;
  std::vector<std::unique_ptr<filters::Resampler>> decimators;
  std::vector<std::vector<double>*> outputs;
  for (const auto& [q, out] : std::initializer_list<std::pair<Quantity, std::vector<double>*>>{
           {Quantity::kRotarySpeed, &series.rpm},
           {Quantity::kFeedPressure, &series.feed_psi},
           {Quantity::kRotarySpeedSetpoint, &series.rpm_setpoint},
           {Quantity::kFeedSetpoint, &series.feed_setpoint_psi}}) {
    if (const auto channel = reader.ChannelOf(q)) {
      columns.push_back(*channel);
      decimators.push_back(std::make_unique<filters::Decimator>(factor, sos, fs));
      outputs.push_back(out);
    }
  }
  filters::MultichannelDecimator decimator(columns, std::move(decimators));
  std::vector<std::vector<double>> decimated(columns.size());
  acquisition::Block block;
  while (reader.Next(block)) decimator.ProcessBlock(block.channels, decimated);
  decimator.Flush(decimated);
  for (std::size_t i = 0; i < outputs.size(); ++i) *outputs[i] = std::move(decimated[i]);
  return series;
}

}  // namespace drillkit::identification
