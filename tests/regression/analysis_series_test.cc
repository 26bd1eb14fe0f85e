// The 10 Hz analysis series of a synth log against the log's truth: every state's steady
// W, N, P_dist and R, averaged over the state's last 5 s less a 2 s tail trim (the depth
// FIR looks 1.6 s ahead once its delay is removed).
#include "regression/analysis_series.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/json_reader.h"
#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::regression {
namespace {

struct Means {
  double feed = 0, rpm = 0, dist = 0, rate = 0;
  int count = 0;
};

Means Average(const AnalysisSeries& s, double from_s, double to_s) {
  Means m;
  for (const SeriesRow& r : s.rows) {
    if (r.time_s < from_s || r.time_s > to_s || !std::isfinite(r.rate_ft_per_hr)) continue;
    m.feed += r.feed_psi, m.rpm += r.rpm, m.dist += r.dist_psi, m.rate += r.rate_ft_per_hr;
    ++m.count;
  }
  if (m.count > 0) m.feed /= m.count, m.rpm /= m.count, m.dist /= m.count, m.rate /= m.count;
  return m;
}

TEST(AnalysisSeries, SteadyValuesMatchTheSynthTruth) {
  const std::string log = testing::SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const std::string map_path = acquisition::SidecarMapPath(log);
  acquisition::RecordingReader reader(log, acquisition::ReadChannelMap(map_path), map_path);
  SeriesSettings settings;
  settings.friction =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"))
          .rotation_friction;
  const AnalysisSeries series = DeriveSeries(reader, map_path, settings);
  const auto truth =
      ReadJsonFile(testing::SourcePath("samples/logs/feed-steps-five-rocks.truth.json"));
  EXPECT_NEAR(series.rows.size(), truth["duration_s"].get<double>() * 10.0, 2.0);
  for (const auto& state : truth["states"]) {
    const double end = state["end_s"];
    const auto& steady = state["steady"];
    SCOPED_TRACE(std::to_string(end));
    const Means m = Average(series, end - 7.0, end - 2.0);
    ASSERT_GT(m.count, 40);
    // Tolerances: W and P_dist carry 4 and 8 psi noise and 2.4 psi A/D steps (averaged over
    // 50 samples); N 0.4 rev/min; R comes from a depth quantised to 0.02 ft, differenced:
    // over the window that is 0.02 ft / 5 s = 14 ft/hr at worst, 3 % plus 3 ft/hr in practice.
    EXPECT_NEAR(m.feed, steady["feed_psi"].get<double>(), 2.0);
    EXPECT_NEAR(m.rpm, steady["rpm"].get<double>(), 0.3);
    EXPECT_NEAR(m.dist, steady["dist_psi"].get<double>(), 3.0);
    const double rate = steady["rate_ft_per_hr"];
    EXPECT_NEAR(m.rate, rate, 3.0 + 0.03 * rate);
  }
  // Across the rod changes R is unknown, never a spike.
  for (const auto& change : truth["rod_changes"]) {
    for (const SeriesRow& r : series.rows) {
      if (r.time_s > change["start_s"].get<double>() + 1.0 &&
          r.time_s < change["end_s"].get<double>()) {
        EXPECT_TRUE(std::isnan(r.rate_ft_per_hr)) << r.time_s;
      }
    }
  }
}

TEST(AnalysisSeries, RateMustBeAWholeMultipleOfTheAnalysisRate) {
  const std::string log = testing::SourcePath("samples/logs/actuator-steps.flac");
  const std::string map_path = acquisition::SidecarMapPath(log);
  acquisition::RecordingReader reader(log, acquisition::ReadChannelMap(map_path), map_path);
  SeriesSettings settings;
  settings.analysis_rate_hz = 3.0;
  EXPECT_THAT(
      [&] { DeriveSeries(reader, map_path, settings); },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("expected a whole multiple")));
}

}  // namespace
}  // namespace drillkit::regression
