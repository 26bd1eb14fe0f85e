// The 10 Hz analysis series of a synth log against the log's truth: every state's steady
// W, N, P_dist and R, averaged over the state's last 5 s less a 2 s tail trim (the depth
// FIR looks 1.6 s ahead once its delay is removed).
#include "regression/analysis_series.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/json_reader.h"
#include "filters/fir.h"
#include "filters/iir.h"
#include "filters/response.h"
#include "filters/zero_phase.h"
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

// StreamSeries gives each row once it is final, while the log is still being read, and the
// rows are what the whole-record definitions give once it is read: depth the delay-compensated
// FIR over the whole hole-depth column, R its first difference wherever the FIR reaches no
// off-bottom row, and an other channel unknown exactly where the reader's spans cover the row
// (the FLAC log's samples are all finite): the dying bailing air's span begins 5 s before it
// is found flat, so rows held too briefly would keep values there.
TEST(AnalysisSeries, StreamedRowsAreFinalWhileTheLogIsRead) {
  const std::string log = testing::SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const std::string map_path = acquisition::SidecarMapPath(log);
  const auto reader = OpenSeriesReader(log, acquisition::ReadChannelMap(map_path), map_path);
  struct Recorder final : SeriesConsumer {
    explicit Recorder(const acquisition::RecordingReader& r) : reader(r) {}
    void Begin(const SeriesLayout& l) override { layout = l; }
    void Take(std::span<const SeriesRow> taken, std::span<const double> values) override {
      const double read_s =
          static_cast<double>(reader.samples_read()) / reader.info().sample_rate_hz;
      if (rows.empty()) first_read_s = read_s;
      for (const SeriesRow& r : taken) worst_lag_s = std::max(worst_lag_s, read_s - r.time_s);
      rows.insert(rows.end(), taken.begin(), taken.end());
      others.insert(others.end(), values.begin(), values.end());
    }
    const acquisition::RecordingReader& reader;
    SeriesLayout layout;
    std::vector<SeriesRow> rows;
    std::vector<double> others;
    double first_read_s = 0.0, worst_lag_s = 0.0;
  } recorder(*reader);
  StreamSeries(*reader, map_path, {}, recorder);
  const double log_s = static_cast<double>(reader->samples_read()) / reader->info().sample_rate_hz;
  const std::size_t n = recorder.rows.size();
  ASSERT_NEAR(static_cast<double>(n), log_s * 10.0, 2.0);
  // Held no longer than a block (16384 samples, 164 s at the log's 100 Hz), the head
  // position's 120 s flat window, the FIR's 1.6 s look-ahead and a second of rows made late
  // by the filters.
  const double block_s = 16384.0 / reader->info().sample_rate_hz;
  EXPECT_LT(recorder.first_read_s, log_s / 10.0);
  EXPECT_LE(recorder.worst_lag_s, block_s + 120.0 + 1.6 + 1.0);

  std::vector<double> hole(n);
  for (std::size_t m = 0; m < n; ++m) hole[m] = recorder.rows[m].hole_depth_ft;
  const SeriesSettings thesis;
  const std::vector<double> depth = filters::FilterDelayCompensated(
      filters::FirLowPass(thesis.depth_fir_order, thesis.depth_fir_cutoff_hz, 10.0), hole);
  std::size_t rates = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const SeriesRow& r = recorder.rows[m];
    SCOPED_TRACE(r.time_s);
    ASSERT_EQ(r.depth_ft, depth[m]);
    bool clear = m > 0;
    for (std::size_t j = m >= 17 ? m - 17 : 0; j <= std::min(n - 1, m + 16); ++j)
      clear = clear && recorder.rows[j].on_bottom;
    if (clear) {
      ++rates;
      EXPECT_EQ(r.rate_ft_per_hr, (depth[m] - depth[m - 1]) * 36000.0);
    } else {
      EXPECT_TRUE(std::isnan(r.rate_ft_per_hr));
    }
  }
  EXPECT_GT(rates, n / 2);
  const std::size_t width = recorder.layout.other_names.size();
  std::size_t covered = 0;
  for (std::size_t i = 0; i < width; ++i) {
    const auto channel = reader->ChannelOf(recorder.layout.other_quantities[i]);
    ASSERT_TRUE(channel.has_value());
    const auto& spans = reader->health()[*channel].spans();
    for (std::size_t m = 0; m < n; ++m) {
      const double t = recorder.rows[m].time_s;
      const bool inside = std::any_of(spans.begin(), spans.end(), [&](const auto& span) {
        return t >= span.start_s && t <= span.end_s;
      });
      covered += inside ? 1 : 0;
      EXPECT_EQ(inside, std::isnan(recorder.others[m * width + i]))
          << recorder.layout.other_names[i] << " at " << t;
    }
  }
  EXPECT_GT(covered, 100u);
}

// SeriesSettings::others keeps only the named channels, each equal to the full series'
// column (the same filters, the same unknown samples), the series' own values unchanged.
TEST(AnalysisSeries, OthersKeepsOnlyTheNamedChannels) {
  const std::string log = testing::SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const AnalysisSeries all = DeriveSeriesOfFile(log, "");
  SeriesSettings settings;
  settings.others = {acquisition::Quantity::kBailingAirPressure};
  const AnalysisSeries some = DeriveSeriesOfFile(log, "", settings);
  const int from = all.OtherColumn(acquisition::Quantity::kBailingAirPressure);
  ASSERT_GE(from, 0);
  ASSERT_GT(all.other_names.size(), 1u);
  ASSERT_EQ(some.other_quantities,
            std::vector<acquisition::Quantity>{acquisition::Quantity::kBailingAirPressure});
  EXPECT_EQ(some.other_names[0], all.other_names[static_cast<std::size_t>(from)]);
  ASSERT_EQ(some.rows.size(), all.rows.size());
  std::size_t unknown = 0;
  for (std::size_t m = 0; m < all.rows.size(); ++m) {
    ASSERT_EQ(some.OthersOf(m).size(), 1u);
    const double a = all.Other(m, from);
    const double b = some.Other(m, 0);
    if (std::isnan(a)) {
      ++unknown;
      EXPECT_TRUE(std::isnan(b)) << m;
    } else {
      EXPECT_EQ(a, b) << m;
    }
    const double feed = all.rows[m].feed_psi;
    EXPECT_TRUE(feed == some.rows[m].feed_psi ||
                (std::isnan(feed) && std::isnan(some.rows[m].feed_psi)))
        << m;
  }
  EXPECT_GT(unknown, 0u);  // the dying transducer's span is unknown in both
}

// A 25 Hz logger export (2.5 inputs an analysis instant: resampled by interpolation), drilling
// 0.01 ft/s at constant W, N and P_rot with its times rounded to the microsecond: instant m
// is at ((m + 1) 5 - 2) / 50 s, the constants pass exactly (the resampler's taps sum to 1),
// the hole depth follows the ramp at that instant (interpolated between the rows either side),
// and R is the ramp's 36 ft/hr wherever the depth FIR is clear of the log's ends.
TEST(AnalysisSeries, TwentyFiveHertzLogIsResampledToTenHertz) {
  const testing::TempDir dir;
  std::string text = "time_s,feed_psi,rpm,rot_psi,depth_ft\n";
  char row[128];
  for (int k = 0; k < 2500; ++k) {
    std::snprintf(row, sizeof row, "%.6f,1200,80,900,%.6f\n", k / 25.0, 0.01 * k / 25.0);
    text += row;
  }
  dir.Write("log25.channels.json", R"({"schema": "drillkit.channels/1",
      "csv": {"index_column": "time_s", "index": "seconds"},
      "channels": [{"column": "feed_psi", "quantity": "feed_pressure", "unit": "psi"},
                   {"column": "rpm", "quantity": "rotary_speed", "unit": "rpm"},
                   {"column": "rot_psi", "quantity": "rotation_pressure", "unit": "psi"},
                   {"column": "depth_ft", "quantity": "hole_depth", "unit": "ft"}]})");
  const AnalysisSeries s = DeriveSeriesOfFile(dir.Write("log25.csv", text), "");
  EXPECT_DOUBLE_EQ(s.rate_hz, 10.0);
  ASSERT_EQ(s.rows.size(), 1000u);  // t_m <= 2499 inputs for m < 1000
  int rates = 0;
  for (std::size_t m = 0; m < s.rows.size(); ++m) {
    const SeriesRow& r = s.rows[m];
    SCOPED_TRACE(m);
    EXPECT_NEAR(r.time_s, (static_cast<double>(m + 1) * 5.0 - 2.0) / 50.0, 1e-12);
    EXPECT_NEAR(r.feed_psi, 1200.0, 1e-9);
    EXPECT_NEAR(r.rpm, 80.0, 1e-9);
    EXPECT_NEAR(r.rot_psi, 900.0, 1e-9);
    // The logged depth's 0.5 s running mean delays it, but every 0.1 s adds 0.001 ft: taken
    // at the nearest row instead, the steps would be 0.0008 and 0.0012 ft in turn.
    if (m > 20) {
      EXPECT_NEAR(r.hole_depth_ft - s.rows[m - 1].hole_depth_ft, 0.001, 2e-6);  // 6 decimals
    }
    if (m > 40 && m + 40 < s.rows.size()) {
      ASSERT_TRUE(std::isfinite(r.rate_ft_per_hr));
      EXPECT_NEAR(r.rate_ft_per_hr, 36.0, 0.05);
      ++rates;
    }
  }
  EXPECT_GT(rates, 900);
}

// A 1 Hz logger export with its own hole depth, written negative downward in m (so the map
// flips it), drilling 0.01 m/s (118.1 ft/hr) at constant W, N and P_rot, its cells empty for
// rows 200-209 (a dropout) and the depth column unknown there too.
std::string OneHertzLog(const testing::TempDir& dir) {
  std::string text = "time_s,feed_bar,rpm,rot_bar,depth_m\n";
  for (int k = 0; k < 600; ++k) {
    const bool gap = k >= 200 && k < 210;
    const std::string depth = std::to_string(-0.01 * k);
    text += std::to_string(k) + (gap ? ",,,," : ",70,60,35," + depth) + "\n";
  }
  dir.Write("slow.channels.json", R"({"schema": "drillkit.channels/1",
      "csv": {"index_column": "time_s", "index": "seconds"},
      "channels": [{"column": "feed_bar", "quantity": "feed_pressure", "unit": "bar"},
                   {"column": "rpm", "quantity": "rotary_speed", "unit": "rpm"},
                   {"column": "rot_bar", "quantity": "rotation_pressure", "unit": "bar"},
                   {"column": "depth_m", "quantity": "hole_depth", "unit": "m",
                    "calibration": {"gain": -1, "offset": 0}}]})");
  return dir.Write("slow.csv", text);
}

// Below 10 Hz the series is at the log's own rate, its filters designed at the same fractions
// of it: as fractions of the rate, their -3 dB points are those of section 5.1's 3.6 Hz
// anti-alias filter on a 10 Hz input and of its depth FIR at 10 Hz. A dropout leaves the filters
// unpoisoned: the rows before it and from two cut-off periods after it hold the constant levels to
// rounding, and R is the true 0.01 m/s wherever the depth FIR (16 samples each side) reaches
// neither the log's start nor the gap.
TEST(AnalysisSeries, OneHertzLogWithALoggedDepthAndADropout) {
  const testing::TempDir dir;
  const AnalysisSeries s = DeriveSeriesOfFile(OneHertzLog(dir), "");
  EXPECT_DOUBLE_EQ(s.rate_hz, 1.0);
  EXPECT_EQ(s.depth_source, acquisition::DepthSource::kLoggedDepth);
  const SeriesSettings thesis;
  const double anti_alias_fraction =
      filters::Summarize(filters::ButterworthLowPass(2, thesis.anti_alias_hz, 10.0), 10.0)
          .minus3db_hz /
      10.0;
  const double fir_fraction =
      filters::Summarize(filters::FirLowPass(thesis.depth_fir_order, thesis.depth_fir_cutoff_hz,
                                             thesis.analysis_rate_hz),
                         thesis.analysis_rate_hz)
          .minus3db_hz /
      thesis.analysis_rate_hz;
  EXPECT_NEAR(s.anti_alias_minus3db_hz, anti_alias_fraction * 1.0, 1e-9);
  EXPECT_NEAR(s.depth_fir_minus3db_hz, fir_fraction * 1.0, 1e-9);
  ASSERT_EQ(s.rows.size(), 600u);
  const double feed_psi = 70.0 * 14.50377377, rate_ft_per_hr = 0.01 * 3600.0 / 0.3048;
  int unknown = 0, rates = 0;
  for (const SeriesRow& r : s.rows) {
    SCOPED_TRACE(r.time_s);
    if (std::isnan(r.feed_psi)) {
      ++unknown;
      EXPECT_GE(r.time_s, 200.0);
      EXPECT_LT(r.time_s, 210.0 + 2.0 / 0.36 + 1.0);
      continue;
    }
    EXPECT_NEAR(r.feed_psi, feed_psi, 1e-6 * feed_psi);
    EXPECT_NEAR(r.rpm, 60.0, 1e-6 * 60.0);
    if (std::isfinite(r.rate_ft_per_hr) && r.time_s > 16.0 && r.time_s < 583.0) {
      ++rates;
      EXPECT_NEAR(r.rate_ft_per_hr, rate_ft_per_hr, 1e-6 * rate_ft_per_hr);
    }
  }
  EXPECT_GE(unknown, 10);
  EXPECT_LE(unknown, 10 + 7);
  EXPECT_GT(rates, 400);
}

TEST(AnalysisSeries, RateBelowAFifthOfAHertzIsRefused) {
  const testing::TempDir dir;
  std::string text = "time_s,feed,rpm,rot,rop\n";
  for (int k = 0; k < 100; ++k) text += std::to_string(10 * k) + ",1000,60,1500,30\n";
  const std::string log = dir.Write("sparse.csv", text);
  dir.Write("sparse.channels.json", R"({"schema": "drillkit.channels/1",
      "csv": {"index_column": "time_s", "index": "seconds"},
      "channels": [{"column": "feed", "quantity": "feed_pressure"},
                   {"column": "rpm", "quantity": "rotary_speed"},
                   {"column": "rot", "quantity": "rotation_pressure"},
                   {"column": "rop", "quantity": "penetration_rate"}]})");
  EXPECT_THAT([&] { DeriveSeriesOfFile(log, ""); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(
                  "sparse.csv: sample rate: expected a rate of at least 0.2 Hz")));
}

}  // namespace
}  // namespace drillkit::regression
