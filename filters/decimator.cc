#include "filters/decimator.h"

#include <string>

#include "core/error.h"
#include "filters/response.h"

namespace drillkit::filters {

Decimator::Decimator(int factor, SosCoefficients anti_alias, double sample_rate_hz)
    : factor_(factor), filter_(std::move(anti_alias)) {
  if (factor < 1) throw Error("the decimation factor must be at least 1");
  const double new_nyquist_hz = 0.5 * sample_rate_hz / factor;
  const double corner_hz = Summarize(filter_.sections(), sample_rate_hz).minus3db_hz;
  if (factor > 1 && corner_hz >= new_nyquist_hz) {
    throw Error("decimating by " + std::to_string(factor) +
                " leaves the anti-alias filter (-3 dB at " + std::to_string(corner_hz) +
                " Hz) above the new Nyquist frequency " + std::to_string(new_nyquist_hz) + " Hz");
  }
}

void Decimator::Reset() {
  filter_.Reset();
  phase_ = 0;
}

void Decimator::SetSteadyState(double level) {
  filter_.SetSteadyState(level);
}

void Decimator::ProcessBlock(std::span<const double> in, std::vector<double>& out) {
  for (const double x : in) {
    const double y = filter_.Process(x);
    if (++phase_ == factor_) {
      out.push_back(y);
      phase_ = 0;
    }
  }
}

}  // namespace drillkit::filters
