// Rock recognition (docs/recognition.md): the HMM against brute-force enumeration, the whole
// chain against random columns whose truth the synth knows, the specific energy against its
// closed form, and the refusals.
#include "pipeline/recognize.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>

#include "core/error.h"
#include "model/model_file.h"
#include "pipeline/synth_recording.h"
#include "regression/recognition_score.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using ::testing::HasSubstr;
using testing::SourcePath;

// Forward-backward and Viterbi equal the marginals and the most probable path found by
// enumerating every path of a 5-interval, 3-state chain: exact to rounding.
TEST(DepthHmm, PosteriorsAndPathEqualEnumeration) {
  std::mt19937_64 random(3);
  std::normal_distribution<double> unit(0.0, 2.0);
  const std::size_t steps = 5, states = 3;
  std::vector<std::vector<double>> ll(steps, std::vector<double>(states));
  for (auto& row : ll)
    for (double& v : row) v = unit(random);
  const std::vector<double> prior = {0.5, 0.3, 0.2};
  const double stay = 0.7;
  const regression::HmmResult hmm = regression::RunDepthHmm(ll, prior, stay);
  std::vector<std::vector<double>> marginal(steps, std::vector<double>(states, 0.0));
  double total = 0.0, best = -1.0;
  std::vector<int> best_path;
  std::vector<int> path(steps, 0);
  for (int code = 0; code < 243; ++code) {
    for (int t = 0, c = code; t < 5; ++t, c /= 3) path[static_cast<std::size_t>(t)] = c % 3;
    double p = prior[static_cast<std::size_t>(path[0])] * std::exp(ll[0][path[0]]);
    for (std::size_t t = 1; t < steps; ++t) {
      const auto from = static_cast<std::size_t>(path[t - 1]);
      const auto to = static_cast<std::size_t>(path[t]);
      p *= (from == to ? stay : (1.0 - stay) * prior[to] / (1.0 - prior[from])) *
           std::exp(ll[t][to]);
    }
    total += p;
    for (std::size_t t = 0; t < steps; ++t) marginal[t][static_cast<std::size_t>(path[t])] += p;
    if (p > best) {
      best = p;
      best_path = path;
    }
  }
  for (std::size_t t = 0; t < steps; ++t) {
    for (std::size_t s = 0; s < states; ++s) {
      EXPECT_NEAR(hmm.posterior[t][s], marginal[t][s] / total, 1e-12) << t << " " << s;
    }
  }
  EXPECT_EQ(hmm.path, best_path);
}

// e = F / A + 2 pi N T / (A R) by hand: 12.25 in bit (117.86 in^2), beta 20 in^2, K_p
// 2 ft lbf/psi; W 1000 psi, N 60 rev/min, P_dist 1200 psi, R 60 ft/hr (12 in/min).
TEST(Recognition, TealeSpecificEnergyIsItsClosedForm) {
  const double area = std::numbers::pi * 12.25 * 12.25 / 4.0;
  const double expected =
      20.0 * 1000.0 / area + 2.0 * std::numbers::pi * 60.0 * (12.0 * 2.0 * 1200.0) / (area * 12.0);
  EXPECT_NEAR(TealeSpecificEnergyPsi({20.0, 2.0}, 12.25, 1000.0, 60.0, 1200.0, 60.0), expected,
              1e-9 * expected);
  // (60 / 300) in/rev over 1 kpsi.
  EXPECT_DOUBLE_EQ(DrillabilityInPerRevPerKpsi(1000.0, 60.0, 60.0), 0.2);
}

// The model without Sandy Shale (its laws lie within 1.3 % of Lawson Shale's at the drilling
// point), each law's spread that of the columns' layers.
model::DrillModel SeparableModel(double spread_ln) {
  model::DrillModel m = model::ReadModelFile(SourcePath("samples/models/delta-mine-1990.json"));
  m.rocks.erase("sandy_shale");
  for (auto& [id, rock] : m.rocks) {
    rock.penetration_rate.fit.residual_sd_ln = spread_ln;
    rock.disturbance_pressure->fit.residual_sd_ln = spread_ln;
  }
  return m;
}

// Six random columns drilled by the synth, recorded at 100 Hz through the field instruments
// and read back through the signal chain, recognised at 0.25 ft. The layers vary by 2 % (ln)
// about their rock: the four rocks then lie at least 4 spreads apart in R or P_dist, and the
// bars below hold with room (measured: 32 of 32 interfaces, 99.8 % of the depth, all of the
// foreign rock flagged). Two of the seeds hold a rock the model lacks.
TEST(Recognition, FindsRandomColumnsFromTheirSyntheticLogs) {
  const model::DrillModel model = SeparableModel(0.02);
  testing::TempDir dir;
  sim::Protocol protocol;
  protocol.start_depth_ft = 1.0;
  regression::RecognitionScore score;
  for (const std::uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    sim::RandomColumnSettings column;
    column.seed = seed;
    column.layer_sd_ln = 0.02;
    column.foreign_share = 0.5;
    const SynthesizedColumn drawn = SynthesizeRandomColumn(
        model, column, protocol, (dir.path() / ("c" + std::to_string(seed) + ".flac")).string());
    regression::RecognitionSettings settings;
    settings.interval_ft = 0.25;
    const regression::Recognition r = regression::RecognizeRock(model, {drawn.samples}, settings);
    for (const std::string& note : r.notes) EXPECT_THAT(note, ::testing::Not(HasSubstr("spread")));
    score.Add(regression::ScoreRecognition(r, drawn.truth, settings.interval_ft));
  }
  std::printf("interfaces %d of %d, depth %.2f of %.2f ft, foreign %.2f of %.2f ft\n",
              score.interfaces_found, score.interfaces, score.depth_right_ft, score.depth_ft,
              score.foreign_flagged_ft, score.foreign_depth_ft);
  ASSERT_GT(score.interfaces, 20);
  ASSERT_GT(score.foreign_depth_ft, 1.0);
  EXPECT_GE(score.interfaces_found, score.interfaces - 1);
  EXPECT_GE(score.depth_right_ft, 0.97 * score.depth_ft);
  EXPECT_GE(score.foreign_flagged_ft, 0.9 * score.foreign_depth_ft);
}

// Columns of the five rocks with layers spread 5 % (the bench's), scored without a prior and
// with a neighbour's column (the truth, each interface moved by 0.3 ft sd) as the strata prior.
// The laws alone cannot tell Lawson from Sandy Shale, nor always Bankston Fork from Brereton
// Limestone (docs/recognition.md); the neighbour's column can. Seeds 101-110, none of the
// bench's.
struct PriorScores {
  regression::RecognitionScore alone, with_prior;
};
PriorScores ScoreWithAndWithoutPrior(
    const model::DrillModel& model,
    double layer_sd_ln,
    const std::function<model::Strata(const model::Strata&, std::uint64_t)>& prior_of) {
  testing::TempDir dir;
  sim::Protocol protocol;
  protocol.start_depth_ft = 1.0;
  PriorScores scores;
  for (std::uint64_t seed = 101; seed <= 110; ++seed) {
    sim::RandomColumnSettings column;
    column.seed = seed;
    column.layer_sd_ln = layer_sd_ln;
    const SynthesizedColumn drawn =
        SynthesizeRandomColumn(model, column, protocol, (dir.path() / "c.flac").string());
    regression::RecognitionSettings settings;
    settings.interval_ft = 0.25;
    scores.alone.Add(regression::ScoreRecognition(
        regression::RecognizeRock(model, {drawn.samples}, settings), drawn.truth, 0.25));
    settings.strata_prior = prior_of(drawn.truth, seed);
    scores.with_prior.Add(regression::ScoreRecognition(
        regression::RecognizeRock(model, {drawn.samples}, settings), drawn.truth, 0.25));
  }
  return scores;
}

TEST(Recognition, ANeighboursColumnAsPriorTellsApartWhatTheLawsCannot) {
  model::DrillModel model = model::ReadModelFile(SourcePath("samples/models/delta-mine-1990.json"));
  for (auto& [id, rock] : model.rocks) {
    rock.penetration_rate.fit.residual_sd_ln = 0.05;
    rock.disturbance_pressure->fit.residual_sd_ln = 0.05;
  }
  const PriorScores s =
      ScoreWithAndWithoutPrior(model, 0.05, [](const model::Strata& truth, std::uint64_t seed) {
        return sim::NeighbourColumn(truth, 0.3, seed + 1000);
      });
  std::printf("alone: depth %.2f of %.2f ft, interfaces %d of %d; with the prior: %.2f ft, %d\n",
              s.alone.depth_right_ft, s.alone.depth_ft, s.alone.interfaces_found,
              s.alone.interfaces, s.with_prior.depth_right_ft, s.with_prior.interfaces_found);
  // Measured: 237.66 of 275.49 ft (86 %) alone, 270.67 ft (98 %) with the prior.
  EXPECT_LT(s.alone.depth_right_ft, 0.9 * s.alone.depth_ft);  // the laws' limit
  EXPECT_GE(s.with_prior.depth_right_ft, 0.97 * s.with_prior.depth_ft);
  EXPECT_GE(s.with_prior.interfaces_found, s.alone.interfaces_found);
  EXPECT_GE(s.with_prior.foreign_flagged_ft, 0.9 * s.with_prior.foreign_depth_ft);
}

// A prior column that is wrong everywhere (each layer given the next rock of the model) does
// not override rocks whose laws are clear: the evidence of a layer outweighs the prior's
// 1 - prior_doubt.
TEST(Recognition, AWrongPriorColumnDoesNotOverrideClearEvidence) {
  const model::DrillModel model = SeparableModel(0.02);
  std::vector<std::string> rocks;
  for (const auto& [id, rock] : model.rocks) rocks.push_back(id);
  const PriorScores s =
      ScoreWithAndWithoutPrior(model, 0.02, [&](const model::Strata& truth, std::uint64_t) {
        std::vector<model::Layer> layers = truth.layers();
        for (model::Layer& layer : layers) {
          const auto at = std::find(rocks.begin(), rocks.end(), layer.rock_id);
          if (at != rocks.end()) layer.rock_id = rocks[(at - rocks.begin() + 1) % rocks.size()];
        }
        return model::Strata(layers);
      });
  std::printf("alone: depth %.2f of %.2f ft; with the wrong prior: %.2f ft\n",
              s.alone.depth_right_ft, s.alone.depth_ft, s.with_prior.depth_right_ft);
  // Measured: 273.46 of 273.73 ft alone, 273.45 ft with the wrong prior.
  EXPECT_GE(s.with_prior.depth_right_ft, 0.97 * s.with_prior.depth_ft);
}

// Three neighbouring holes through one column, its interfaces 0.2 ft higher, level and 0.2 ft
// lower from hole to hole (a standard deviation of 0.2 ft). Each recognised alone, they agree
// on the column: each interface at its mean depth, 3.0 and 5.5 ft, and its top_sd_ft the
// spread, 0.2 ft, each to within 0.02 ft (one hole places an interface to about 0.01 ft). The
// column reads back as a scenario's known strata. Pooled instead, the holes' evidence mixes
// rocks where their interfaces differ.
TEST(Recognition, NeighbouringHolesGiveEachInterfaceItsSpread) {
  const model::DrillModel model = SeparableModel(0.02);
  testing::TempDir dir;
  sim::Protocol protocol;
  protocol.start_depth_ft = 1.0;
  protocol.end_depth_ft = 7.5;
  std::vector<regression::Recognition> each;
  regression::RecognitionSettings settings;
  settings.interval_ft = 0.25;
  for (const double shift : {-0.2, 0.0, 0.2}) {
    const model::Strata strata({{0.0, 3.0 + shift, "anvil_rock_sandstone"},
                                {3.0 + shift, 5.5 + shift, "brereton_limestone"},
                                {5.5 + shift, 8.0, "lawson_shale"}});
    const std::string path = (dir.path() / ("h" + std::to_string(each.size()) + ".flac")).string();
    const SynthRecording recording =
        WriteSyntheticRecording(model, strata, protocol, SynthRecordingOptions{}, path);
    const auto reader = regression::OpenSeriesReader(path, recording.map, path);
    regression::SeriesSettings series;
    series.friction = model.rotation_friction;
    DrillingSampleCollector samples;
    regression::StreamSeries(*reader, path, series, samples);
    each.push_back(regression::RecognizeRock(model, {samples.samples()}, settings));
  }
  const auto column = regression::AgreedColumn(each);
  ASSERT_TRUE(column.has_value());
  ASSERT_EQ(column->size(), 3u);
  EXPECT_EQ((*column)[1].rock, "brereton_limestone");
  EXPECT_NEAR((*column)[1].top_ft, 3.0, 0.02);
  EXPECT_NEAR((*column)[2].top_ft, 5.5, 0.02);
  EXPECT_NEAR((*column)[1].top_sd_ft, 0.2, 0.02);
  EXPECT_NEAR((*column)[2].top_sd_ft, 0.2, 0.02);
  regression::Recognition r;
  r.layers = *column;
  const model::Strata read =
      model::StrataFromJson(RecognizedStrataJson(r, "three holes"), "recognized.json");
  EXPECT_DOUBLE_EQ(read.layers()[1].top_sd_ft, (*column)[1].top_sd_ft);
  each[1].layers.pop_back();
  EXPECT_FALSE(regression::AgreedColumn(each).has_value());
}

// A perfect recognition scores perfectly, and one called wrong over a known share scores that.
TEST(Recognition, ScoreCountsDepthAndInterfaces) {
  const model::Strata truth({{0.0, 2.0, "a"}, {2.0, 3.0, "foreign"}, {3.0, 5.0, "b"}});
  regression::Recognition r;
  r.states = {"a", "b", regression::kUnknownRock};
  r.layers = {{0.0, 2.1, "a", 0.9, 2},
              {2.1, 3.0, regression::kUnknownRock, 0.8, 1},
              {3.0, 5.0, "a", 0.7, 2}};
  const regression::RecognitionScore s = regression::ScoreRecognition(r, truth, 0.25);
  EXPECT_EQ(s.interfaces, 2);
  EXPECT_EQ(s.interfaces_found, 2);
  EXPECT_DOUBLE_EQ(s.depth_ft, 5.0);
  EXPECT_NEAR(s.depth_right_ft, 2.0 + 0.9, 1e-12);  // b called a over 3-5 ft, 2-2.1 ft a
  EXPECT_NEAR(s.foreign_flagged_ft, 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(s.foreign_depth_ft, 1.0);
}

TEST(Recognition, RefusesWhatItCannotRead) {
  const model::DrillModel model = SeparableModel(0.02);
  EXPECT_THROW(regression::RecognizeRock(model, {{}}), Error);
  regression::RecognitionSettings bad;
  bad.interval_ft = 0.0;
  EXPECT_THROW(regression::RecognizeRock(model, {{{1.0, 1000, 80, 60, 1200}}}, bad), Error);
  const std::string volve =
      std::string(DRILLKIT_SHARED_DIR) + "/data/public/volve-usrop/USROP_A1_F-7_depth.csv";
  std::string message;
  try {
    RecognizeLogs(model, {volve},
                  SourcePath("tests/acquisition/maps/equinor-depth-log.channels.json"), {});
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr("USROP_A1_F-7_depth.csv: index: expected a time-indexed log"));
  EXPECT_THAT(message, HasSubstr("expected a time-indexed log"));
}

}  // namespace
}  // namespace drillkit::pipeline
