#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "regression/analysis_series.h"
#include "regression/recognition.h"
#include "sim/protocol.h"
#include "sim/random_strata.h"

namespace drillkit::pipeline {

// A series' drilling samples as it streams (regression::StreamSeries), the series itself
// never held: rows on bottom below the collar, the bit turning at least kMinDrillingRpm, W
// and R known and positive; P_dist NaN where unknown.
class DrillingSampleCollector final : public regression::SeriesConsumer {
 public:
  void Begin(const regression::SeriesLayout& layout) override { rate_hz_ = layout.rate_hz; }
  void Take(std::span<const regression::SeriesRow> rows, std::span<const double> others) override;
  double rate_hz() const { return rate_hz_; }
  std::vector<regression::DrillingSample>& samples() { return samples_; }

 private:
  double rate_hz_ = 0.0;
  std::vector<regression::DrillingSample> samples_;
};

// A random column drilled by the synth (sim::DrawRandomColumn, the protocol's drilling to the
// column's bottom), recorded through the field instruments into `path` and read back through
// the signal chain: the column's truth and the drilling samples recognition reads.
struct SynthesizedColumn {
  model::Strata truth;
  std::vector<regression::DrillingSample> samples;
};
SynthesizedColumn SynthesizeRandomColumn(const model::DrillModel& model,
                                         const sim::RandomColumnSettings& column,
                                         sim::Protocol protocol,
                                         const std::string& path);

struct RecognizedLogs {
  regression::Recognition recognition;
  std::vector<std::string> messages;  // per log: its samples; the readers' warnings
};

// `drillkit recognize`: each time-indexed log through the signal chain (P_dist from the
// model's friction line, eq 5.9), then the rock recognised from all of them, pooled per
// interval. Logs of neighbouring holes that, each recognised alone, agree on the column give
// it with each interface at its mean depth and its spread (regression::AgreedColumn). `model` has
// its laws in feed pressure (InFeedPressure). Throws drillkit::InputError naming a depth-indexed
// log (its rows are interval means already, without the samples the interfaces are placed by) and a
// log without drilling samples.
RecognizedLogs RecognizeLogs(const model::DrillModel& model,
                             const std::vector<std::string>& logs,
                             const std::string& map_path,
                             const regression::RecognitionSettings& settings);

// The recognised column as `drillkit.strata/1`, each layer with its confidence.
nlohmann::json RecognizedStrataJson(const regression::Recognition& recognition,
                                    const std::string& description);

// The per-interval table (docs/recognition.md): the means, each state's posterior, the rock
// believed, Teale's specific energy (where the model has the rig's hydraulics and bit) and
// the drillability index.
void WriteRecognitionCsv(const regression::Recognition& recognition,
                         const model::DrillModel& model,
                         std::ostream& out);

// Teale's specific energy (1965), e = F / A + 2 pi N T / (A R), in psi (in lbf per in^3):
// F = beta W the weight on bit (eq 4.9), T = 12 K_p P_dist in in lbf (eq 4.12, the bit's
// share of the rotation load), A the bit's area, R in in/min.
double TealeSpecificEnergyPsi(const model::Hydraulics& hydraulics,
                              double bit_diameter_in,
                              double feed_psi,
                              double rpm,
                              double dist_psi,
                              double rate_ft_per_hr);

// The drillability index: penetration per revolution per 1000 psi of feed pressure,
// (R / 5N) / (W / 1000) in in/rev per kpsi.
double DrillabilityInPerRevPerKpsi(double feed_psi, double rpm, double rate_ft_per_hr);

}  // namespace drillkit::pipeline
