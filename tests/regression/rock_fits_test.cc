// Steady-state fits of chapter 5 against truth: the synth logs' generating model
// (samples/models/delta-mine-1990.json), closed forms on built tables, and numpy's
// least-squares solution of the laboratory sweeps (tests/regression/golden/).
#include "regression/rock_fits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/json_reader.h"
#include "model/model_file.h"
#include "regression/friction.h"
#include "regression/least_squares.h"
#include "regression/segmentation.h"
#include "tests/test_support.h"

namespace drillkit::regression {
namespace {

using ::testing::HasSubstr;

// What is done to a state's steady window of the 10 Hz series, to corrupt it.
enum class Corruption { kBitBalling, kSpike, kDeadSpan };

// The three sample logs observed as `drillkit observe` does: the friction line fitted from
// the actuator log's rotary steps in air, then every state of the five-rock tests, with
// `corrupt` applied to the states it names (by their row in the table).
ObservationTable SampleTable(const std::map<std::size_t, Corruption>& corrupt = {}) {
  const model::Strata strata =
      model::ReadStrataFile(testing::SourcePath("samples/strata/synthetic-test-bench.json"));
  std::vector<AnalysisSeries> series;
  for (const char* name : {"actuator-steps", "feed-steps-five-rocks", "speed-steps-five-rocks"})
    series.push_back(
        DeriveSeriesOfFile(testing::SourcePath(std::string("samples/logs/") + name + ".flac"), ""));
  std::vector<Observation> in_air;
  for (const AnalysisSeries& s : series) {
    for (const Observation& o : Observe(s, FindAirStates(s).states, strata)) in_air.push_back(o);
  }
  const FrictionFit friction = FitFrictionLine(in_air);
  ObservationTable table;
  int log = 0;
  for (AnalysisSeries& s : series) {
    const std::vector<State> states = FindStates(s).states;
    for (const State& state : states) {
      const auto it = corrupt.find(table.rows.size() + (&state - states.data()));
      if (it == corrupt.end()) continue;
      int k = 0;
      for (SeriesRow& row : s.rows) {
        if (row.time_s < state.steady_from_s || row.time_s > state.steady_to_s) continue;
        ++k;
        switch (it->second) {
          case Corruption::kBitBalling:  // the bit stops cutting as well: R down by 40 %
            row.rate_ft_per_hr *= 0.6;
            break;
          case Corruption::kSpike:  // a feed transducer glitch: 3000 psi high for 5 s
            if (k > 50 && k <= 100) row.feed_psi += 3000.0;
            break;
          case Corruption::kDeadSpan:  // the head position dead for half the window
            if (k % 2 == 0) row.rate_ft_per_hr = std::nan("");
            break;
        }
      }
    }
    for (const Observation& o : Observe(s, states, strata, friction.line)) {
      table.logs.push_back("log " + std::to_string(log));
      table.rows.push_back(o);
    }
    ++log;
  }
  return table;
}

// The bounds: x and y within 0.05, b within 0.03, predicted R and P_dist within 5 %
// of the truth at every observed (W, N); the droop within 5 %. Nothing is discarded: the
// sample logs have no corrupted states.
TEST(FitSteadyState, RecoversTheModelFromTheSampleLogs) {
  const model::DrillModel truth =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  const ObservationTable table = SampleTable();
  const SteadyStateFits fits = FitSteadyState(table);
  ASSERT_EQ(fits.rocks.size(), 5u);
  for (const RockFits& rock : fits.rocks) {
    SCOPED_TRACE(rock.rock);
    ASSERT_TRUE(rock.rate.ok()) << rock.rate.skipped;
    ASSERT_TRUE(rock.disturbance.ok()) << rock.disturbance.skipped;
    const model::Rock& want = truth.rocks.at(rock.rock);
    EXPECT_NEAR(rock.PowerLaw()->x.value, want.penetration_rate.x, 0.05);
    EXPECT_NEAR(rock.PowerLaw()->y->value, want.penetration_rate.y, 0.05);
    EXPECT_NEAR(rock.Disturbance()->b.value, want.disturbance_pressure->b, 0.03);
    EXPECT_TRUE(rock.rate.discarded.empty());
    EXPECT_EQ(rock.rate.observations, 15);  // 9 feed states and 6 speed states per rock
    EXPECT_GT(rock.rate.r2, 0.999);
    for (const Observation& o : table.rows) {
      if (o.rock != rock.rock) continue;
      const double r =
          std::exp(rock.PowerLaw()->ln_k.value + rock.PowerLaw()->x.value * std::log(o.w) +
                   rock.PowerLaw()->y->value * std::log(o.rpm));
      const double r_true = want.penetration_rate.RateFtPerHr(o.w, o.rpm);
      EXPECT_NEAR(r, r_true, 0.05 * r_true) << o.w << " psi, " << o.rpm << " rev/min";
      const double d =
          std::exp(rock.Disturbance()->ln_a.value) * std::pow(o.w, rock.Disturbance()->b.value);
      const double d_true = want.disturbance_pressure->DistPsi(o.w);
      EXPECT_NEAR(d, d_true, 0.05 * d_true) << o.w << " psi";
    }
    // The generating law is the power law: it is the best form by AIC.
    EXPECT_EQ(rock.best_form, "R = K W^x N^y (R space)");
    // R space and log space agree on noise this small.
    EXPECT_NEAR(rock.rate_linear.Find("x")->value, rock.PowerLaw()->x.value, 0.02);
  }
  ASSERT_TRUE(fits.droop.ok()) << fits.droop.skipped;
  EXPECT_NEAR(fits.DroopK()->value, truth.rotary_droop.rpm_per_psi,
              0.05 * truth.rotary_droop.rpm_per_psi);
}

// 20 % of the states corrupted (15 of 75, three in each rock: bit balling in feed tests,
// feed spikes, dead channel spans): the same bounds hold, and the corrupted states are the
// ones the R fit discards, each for its own reason.
TEST(FitSteadyState, CorruptedStatesAreTheOnesDiscarded) {
  const model::DrillModel truth =
      model::ReadModelFile(testing::SourcePath("samples/models/delta-mine-1990.json"));
  // Three states of each rock, chosen in the clean table: for balling the third state of a
  // feed test (R must fall from the state before), a later feed state for the spike, a
  // speed state for the dead span.
  const ObservationTable clean = SampleTable();
  std::map<std::size_t, Corruption> corrupt;
  std::map<std::string, int> feed_seen, speed_seen;
  for (std::size_t i = 0; i < clean.rows.size(); ++i) {
    const Observation& o = clean.rows[i];
    if (o.state.stepped == "feed") {
      const int k = ++feed_seen[o.rock];
      if (k == 3) corrupt[i] = Corruption::kBitBalling;
      if (k == 6) corrupt[i] = Corruption::kSpike;
    } else if (++speed_seen[o.rock] == 3) {
      corrupt[i] = Corruption::kDeadSpan;
    }
  }
  ASSERT_EQ(corrupt.size(), 15u);
  const ObservationTable table = SampleTable(corrupt);
  ASSERT_EQ(table.rows.size(), 75u);
  const SteadyStateFits fits = FitSteadyState(table);
  std::map<std::size_t, std::string> discarded;
  for (const RockFits& rock : fits.rocks) {
    SCOPED_TRACE(rock.rock);
    ASSERT_TRUE(rock.rate.ok()) << rock.rate.skipped;
    const model::Rock& want = truth.rocks.at(rock.rock);
    EXPECT_NEAR(rock.PowerLaw()->x.value, want.penetration_rate.x, 0.05);
    EXPECT_NEAR(rock.PowerLaw()->y->value, want.penetration_rate.y, 0.05);
    EXPECT_NEAR(rock.Disturbance()->b.value, want.disturbance_pressure->b, 0.03);
    EXPECT_NEAR(rock.rate.discarded_fraction, 0.2, 1e-12);
    for (const Discarded& d : rock.rate.discarded) discarded[d.row] = d.reason;
    for (const Discarded& d : rock.disturbance.discarded)
      EXPECT_TRUE(corrupt.count(d.row)) << d.row;
  }
  ASSERT_EQ(discarded.size(), corrupt.size());
  for (const auto& [row, kind] : corrupt) {
    SCOPED_TRACE(row);
    ASSERT_TRUE(discarded.count(row));
    EXPECT_THAT(discarded[row], HasSubstr(kind == Corruption::kBitBalling ? "bit balling"
                                          : kind == Corruption::kSpike    ? "robust sigmas"
                                                                          : "dead channel span"));
  }
}

// A built table: R = 0.01 W^0.8 N^1.1 exactly at a 4 x 4 grid of (W, N), one test per N.
ObservationTable Exact() {
  ObservationTable t;
  int test = 0;
  for (const double n : {40.0, 60.0, 80.0, 100.0}) {
    ++test;
    for (const double w : {500.0, 1000.0, 1500.0, 2000.0}) {
      Observation o;
      o.rock = "rock";
      o.state.test = test;
      o.state.stepped = "feed";
      o.w = w, o.rpm = n;
      o.rate_ft_per_hr = 0.01 * std::pow(w, 0.8) * std::pow(n, 1.1);
      o.rn_in_per_rev = o.rate_ft_per_hr / (5.0 * n);
      o.dist = 3.0 * std::pow(w, 0.75);
      o.rotation = o.dist + 300.0;
      o.rpm_setpoint = std::nan("");
      o.valid_fraction = 1.0;
      t.logs.push_back("built");
      t.rows.push_back(o);
    }
  }
  return t;
}

TEST(FitSteadyState, ExactDataExactCoefficients) {
  const SteadyStateFits fits = FitSteadyState(Exact());
  const RockFits& r = fits.rocks.at(0);
  EXPECT_NEAR(r.PowerLaw()->ln_k.value, std::log(0.01), 1e-10);
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-12);
  EXPECT_NEAR(r.PowerLaw()->y->value, 1.1, 1e-12);
  EXPECT_NEAR(r.rate.r2, 1.0, 1e-12);
  EXPECT_NEAR(r.rate.smearing, 1.0, 1e-12);
  EXPECT_NEAR(r.Disturbance()->b.value, 0.75, 1e-12);
  EXPECT_NEAR(std::exp(r.Disturbance()->ln_a.value), 3.0, 1e-10);
  EXPECT_NEAR(r.rate_linear.Find("x")->value, 0.8, 1e-8);
  EXPECT_FALSE(fits.droop.ok());  // no set-point recorded
}

// Each corruption is discarded with its reason, the rest fitted exactly.
TEST(FitSteadyState, CorruptedObservationsAreDiscardedWithTheirReasons) {
  ObservationTable t = Exact();
  t.rows[5].rate_ft_per_hr *= 3.0;                              // a spike in R: an outlier
  t.rows[10].valid_fraction = 0.4;                              // a dead channel span
  t.rows[15].rate_ft_per_hr = t.rows[14].rate_ft_per_hr * 0.7;  // R fell as W rose: balling
  t.rows[3].w = 0.0;                                            // a dead feed transducer
  const RockFits r = FitSteadyState(t).rocks.at(0);
  std::map<std::size_t, std::string> why;
  for (const Discarded& d : r.rate.discarded) why[d.row] = d.reason;
  ASSERT_EQ(why.size(), 4u);
  EXPECT_THAT(why[5], HasSubstr("robust sigmas from the Huber fit"));
  EXPECT_THAT(why[10], HasSubstr("dead channel span"));
  EXPECT_THAT(why[15], HasSubstr("bit balling"));
  EXPECT_THAT(why[3], HasSubstr("not positive"));
  EXPECT_DOUBLE_EQ(r.rate.discarded_fraction, 4.0 / 16.0);
  EXPECT_EQ(r.rate.observations, 12);
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-10);
  EXPECT_NEAR(r.PowerLaw()->y->value, 1.1, 1e-10);
}

// One state far out in ln W with a wrong R would decide x alone; its Cook's distance is far
// above 1 and it is discarded, the exact law recovered from the rest, and the largest
// leverage left reported.
TEST(FitSteadyState, AnInfluentialStateIsScreenedByCooksDistance) {
  ObservationTable t = Exact();
  Observation far = t.rows.front();
  far.w *= 20.0;              // ln W 3 beyond the others: leverage near 1
  far.rate_ft_per_hr *= 0.5;  // and a rate the law does not give
  t.rows.push_back(far);
  t.logs.push_back(t.logs.front());
  FitSettings s;
  s.outlier_sigma = 1e9;  // the Huber rule would catch it too; this is the influence screen's
  const RockFits r = FitSteadyState(t, s).rocks.at(0);
  ASSERT_EQ(r.rate.discarded.size(), 1u);
  EXPECT_EQ(r.rate.discarded[0].row, t.rows.size() - 1);
  EXPECT_EQ(r.rate.discarded[0].Kind(), "high influence");
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-10);
  EXPECT_GT(r.rate.max_leverage, 0.0);
  EXPECT_LT(r.rate.max_leverage, 1.0);
}

// The feed test of table 4.1 B1 drills with the bit not rotating: a state at N = 0.02 rev/min
// and R = 0.04 ft/hr passes "W, N and R positive", and at ln N = -4 it would decide y (an
// independent program's log once fitted y = 0.85 against a true 1.12 so). The physical
// screens keep every such state out of both fits, each with its own reason (the bit not rotating
// even where noise makes R zero or negative), and the law stays exact.
TEST(FitSteadyState, PhysicalScreensKeepTheNonRotatingFeedTestOut) {
  ObservationTable t = Exact();
  const std::size_t exact_rows = t.rows.size();
  for (const auto& [w, rate] : {std::pair{1000.0, 0.04}, {1500.0, 0.0}, {2000.0, -0.01}}) {
    Observation o = t.rows.front();
    o.w = w;
    o.rpm = 0.02;
    o.rate_ft_per_hr = rate;
    o.dist = 50.0;
    t.rows.push_back(o);
    t.logs.push_back(t.logs.front());
  }
  Observation slow = t.rows.front();
  slow.rate_ft_per_hr = 0.1;  // rotating, but not drilling
  t.rows.push_back(slow);
  t.logs.push_back(t.logs.front());
  Observation brief = t.rows.front();
  brief.state.steady_from_s = 100.0;
  brief.state.steady_to_s = 106.0;  // 6 s of steady window
  t.rows.push_back(brief);
  t.logs.push_back(t.logs.front());
  const RockFits r = FitSteadyState(t).rocks.at(0);
  std::map<std::size_t, std::string> why;
  for (const Discarded& d : r.rate.discarded) why[d.row] = d.Kind();
  ASSERT_EQ(why.size(), 5u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(why[exact_rows + k], "bit not rotating");
  EXPECT_EQ(why[exact_rows + 3], "not drilling");
  EXPECT_EQ(why[exact_rows + 4], "short steady window");
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-10);
  EXPECT_NEAR(r.PowerLaw()->y->value, 1.1, 1e-10);
  std::size_t dist_not_rotating = 0;
  for (const Discarded& d : r.disturbance.discarded)
    dist_not_rotating += d.Kind() == "bit not rotating";
  EXPECT_EQ(dist_not_rotating, 3u);
}

// Residuals of exactly +-0.1 in ln R (every point twice, R e^0.1 and R e^-0.1): the fit is
// the exact law, R^2 follows, and Duan's smearing factor is cosh(0.1).
TEST(FitSteadyState, SmearingFactorOfKnownResiduals) {
  ObservationTable t = Exact();
  const std::size_t n = t.rows.size();
  for (std::size_t i = 0; i < n; ++i) {
    Observation up = t.rows[i], down = t.rows[i];
    up.rate_ft_per_hr *= std::exp(0.1);
    down.rate_ft_per_hr *= std::exp(-0.1);
    up.state.test = down.state.test = 0;  // no balling check between the copies
    t.rows[i] = up;
    t.rows.push_back(down);
    t.logs.push_back("built");
  }
  FitSettings s;
  s.min_scale = 0.2;  // residuals of 0.1 are not outliers here
  const RockFits r = FitSteadyState(t, s).rocks.at(0);
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-10);
  EXPECT_NEAR(r.rate.smearing, std::cosh(0.1), 1e-12);
  // SE of x: s^2 = 32 x 0.01 / (32 - 3), (X^T X)^-1 from the design's ln W spread.
  double sxx = 0.0, mean = 0.0;
  for (const double w : {500.0, 1000.0, 1500.0, 2000.0}) mean += std::log(w) / 4.0;
  for (const double w : {500.0, 1000.0, 1500.0, 2000.0})
    sxx += 8.0 * std::pow(std::log(w) - mean, 2);
  const double se_x = std::sqrt(32 * 0.01 / 29.0 / sxx);  // ln W and ln N are orthogonal here
  const Estimate& x = r.rate.parameters.at(1);
  EXPECT_NEAR(x.se, se_x, 1e-12);
  EXPECT_NEAR(x.high95 - x.value, fitting::StudentT95(29) * se_x, 1e-12);
}

TEST(FitSteadyState, FitsThatCannotBeMadeSayWhy) {
  ObservationTable t = Exact();
  t.rows.resize(3);
  t.logs.resize(3);
  EXPECT_THAT(FitSteadyState(t).rocks.at(0).rate.skipped,
              HasSubstr("3 usable observations; a 2-parameter fit needs at least 4"));
  t = Exact();
  for (Observation& o : t.rows) o.w = 1000.0;
  EXPECT_THAT(FitSteadyState(t).rocks.at(0).rate.skipped, HasSubstr("every W is the same"));
  t = Exact();
  for (Observation& o : t.rows) o.dist = std::nan("");
  const RockFits no_dist = FitSteadyState(t).rocks.at(0);
  EXPECT_THAT(no_dist.disturbance.skipped,
              HasSubstr("no observation has P_dist (eq 5.9: the rotation load less a friction "
                        "line, and no line was known"));
  EXPECT_EQ(no_dist.warren_torque.skipped, no_dist.disturbance.skipped);
  EXPECT_TRUE(no_dist.rate.ok());
  // One speed: the reduced law, y reported as not determined.
  t = Exact();
  t.rows.resize(4);
  t.logs.resize(4);
  t.rows.insert(t.rows.end(), t.rows.begin(), t.rows.end());
  t.logs.resize(8, "built");
  const RockFits r = FitSteadyState(t).rocks.at(0);
  ASSERT_TRUE(r.rate.ok()) << r.rate.skipped;
  EXPECT_EQ(r.rate.form, "R = K W^x (one speed)");
  EXPECT_THAT(r.rate.notes.at(0), HasSubstr("y not determined: every N is 40 rev/min"));
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-12);
}

// A dense sweep (every W and N different, as depth intervals of a production log give
// them) varies, however close its neighbouring values: fitted, not refused.
TEST(FitSteadyState, DenseSweepsAreFitted) {
  ObservationTable t;
  for (int i = 0; i < 500; ++i) {
    Observation o;
    o.rock = "rock";
    o.w = 1000.0 + i;
    o.rpm = 60.0 + 0.1 * (i % 97);
    o.rate_ft_per_hr = 0.01 * std::pow(o.w, 0.8) * std::pow(o.rpm, 1.1);
    o.dist = 3.0 * std::pow(o.w, 0.75);
    o.rn_in_per_rev = o.rate_ft_per_hr / (5.0 * o.rpm);
    o.rpm_setpoint = std::nan("");
    o.valid_fraction = 1.0;
    t.logs.push_back("dense");
    t.rows.push_back(o);
  }
  const RockFits r = FitSteadyState(t).rocks.at(0);
  ASSERT_TRUE(r.rate.ok()) << r.rate.skipped;
  EXPECT_NEAR(r.PowerLaw()->x.value, 0.8, 1e-9);
  EXPECT_NEAR(r.PowerLaw()->y->value, 1.1, 1e-9);
  EXPECT_NEAR(r.Disturbance()->b.value, 0.75, 1e-9);
}

// Every number and word of the fits, the numbers exactly (hexadecimal): two descriptions are
// equal only when the fits are the same to the bit.
std::string Described(const LawFit& f) {
  std::ostringstream out;
  out << std::hexfloat << f.form << "|" << f.skipped << "|" << f.r2 << " " << f.r2_linear << " "
      << f.aic << " " << f.residual_sd << " " << f.smearing << " " << f.max_leverage << " "
      << f.observations << " " << f.discarded_fraction << "\n";
  for (const Estimate& e : f.parameters) {
    out << e.name << " " << e.value << " " << e.se << " " << e.low95 << " " << e.high95 << "\n";
  }
  for (const Discarded& d : f.discarded) out << d.row << " " << d.reason << "\n";
  for (const std::string& note : f.notes) out << note << "\n";
  return out.str();
}

std::string Described(const SteadyStateFits& fits) {
  std::string out = Described(fits.droop);
  for (const RockFits& r : fits.rocks) {
    out += r.rock + " " + std::to_string(r.rows) + " " + r.best_form + "\n";
    for (const LawFit* f : {&r.rate, &r.rate_linear, &r.disturbance, &r.warren_torque})
      out += Described(*f);
    for (const LawFit& f : r.alternatives) out += Described(f);
  }
  return out;
}

// The fits on 2, 3 and 8 threads are one thread's to the bit: the five rocks of the sample
// logs with corrupted states (the rocks side by side), the same rows as one rock (its laws
// side by side), and a 20000-row rock with outliers and influential rows (the table gathered
// in spans and joined).
TEST(FitSteadyState, TheFitsAreTheSameOnAnyNumberOfThreads) {
  const ObservationTable clean = SampleTable();
  std::map<std::size_t, Corruption> corrupt;
  for (std::size_t i = 2; i < clean.rows.size(); i += 7) corrupt[i] = Corruption::kBitBalling;
  for (std::size_t i = 4; i < clean.rows.size(); i += 11) corrupt[i] = Corruption::kSpike;
  const ObservationTable rocks = SampleTable(corrupt);
  ObservationTable one_rock = rocks;
  for (Observation& o : one_rock.rows) o.rock = "all";
  ObservationTable large;
  for (std::size_t i = 0; i < 20000; ++i) {
    Observation o;
    o.w = 500.0 + static_cast<double>(i * 7919 % 2000);
    o.rpm = 30.0 + static_cast<double>(i * 104729 % 90);
    o.rate_ft_per_hr = 0.01 * std::pow(o.w, 0.8) * std::pow(o.rpm, 1.1) *
                       std::exp(0.05 * std::sin(0.7 * static_cast<double>(i)));
    if (i % 997 == 0) o.rate_ft_per_hr *= 3.0;  // an outlier
    if (i % 5000 == 1) o.w *= 4.0;              // a lever
    o.dist = 3.0 * std::pow(o.w, 0.75) * (1.0 + 0.02 * std::cos(1.3 * static_cast<double>(i)));
    o.rn_in_per_rev = o.rate_ft_per_hr / (5.0 * o.rpm);
    o.valid_fraction = i % 4001 == 0 ? 0.5 : 1.0;  // a dead channel span
    o.rock = i < 12000 ? "a" : i < 12001 ? "" : "b";
    large.logs.push_back(i < 10000 ? "first" : "second");
    large.rows.push_back(o);
  }
  for (const ObservationTable* t :
       std::vector<const ObservationTable*>{&rocks, &one_rock, &large}) {
    const std::string one = Described(FitSteadyState(*t));
    ASSERT_THAT(one, HasSubstr("R = (a / (N^b W^2) + c / N)^-1 (Warren)"));
    for (const int threads : {2, 3, 8}) {
      EXPECT_EQ(Described(FitSteadyState(*t, {}, threads)), one)
          << threads << " threads, " << t->rows.size() << " rows";
    }
  }
}

// The laboratory PDC sweeps, per test series (bit), against numpy.linalg.lstsq with no
// outlier rule (1e-9: two least-squares solvers on the same 9-24 rows).
TEST(FitSteadyState, LabSweepsMatchNumpy) {
  const ObservationTable t = ReadObservationsCsv(
      std::string(DRILLKIT_SHARED_DIR) + "/data/public/lab-pdc-rop/ROP_data_Akhtarmanesh_SWG.csv",
      ReadObservationColumnMap(
          testing::SourcePath("tests/regression/maps/lab-pdc-rop.columns.json")));
  // numpy fits every row: no outlier rule, no influence screen.
  FitSettings s;
  s.outlier_sigma = 1e9;
  s.max_cooks_distance = std::numeric_limits<double>::infinity();
  const SteadyStateFits fits = FitSteadyState(t, s);
  const auto golden = ReadJsonFile(testing::SourcePath("tests/regression/golden/lab_pdc_rop.json"));
  ASSERT_EQ(fits.rocks.size(), golden["series"].size());
  for (const RockFits& r : fits.rocks) {
    SCOPED_TRACE(r.rock);
    const auto& g = golden["series"][r.rock];
    ASSERT_TRUE(r.rate.ok()) << r.rate.skipped;
    EXPECT_EQ(r.rate.observations, g["observations"].get<int>());
    EXPECT_NEAR(r.PowerLaw()->ln_k.value, g["ln_K"].get<double>(), 1e-9);
    EXPECT_NEAR(r.PowerLaw()->x.value, g["x"].get<double>(), 1e-9);
    if (!g["one_speed"].get<bool>()) {
      EXPECT_NEAR(r.PowerLaw()->y->value, g["y"].get<double>(), 1e-9);
    }
    EXPECT_NEAR(r.rate.r2, g["r2"].get<double>(), 1e-9);
  }
}

}  // namespace
}  // namespace drillkit::regression
