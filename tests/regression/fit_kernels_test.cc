// The vector kernels of the fits (regression/gram_kernels.h, regression/rate_law_kernels.h)
// on every target this CPU runs, against the same sums in long double, term by term from
// their definitions; and the rate laws' derivatives against central differences of the
// cost, which know nothing of the closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/simd.h"
#include "regression/gram_kernels.h"
#include "regression/rate_forms.h"
#include "regression/rate_law_kernels.h"

namespace drillkit::regression {
namespace {

using LongDouble = long double;

// Relative to the larger of |truth| and `floor`: sums of terms of both signs are judged
// beside the size of their terms.
void ExpectClose(
    double got, LongDouble truth, LongDouble floor, double tolerance, const std::string& what) {
  const LongDouble scale = std::max(std::abs(truth), floor);
  EXPECT_LE(std::abs(static_cast<LongDouble>(got) - truth) / scale, tolerance)
      << what << ": " << got << " vs " << static_cast<double>(truth);
}

// Lengths that leave every tail of every lane count, and a long one.
const std::vector<std::size_t> kLengths = {1, 2, 3, 5, 7, 8, 9, 15, 17, 1037};

struct Design {
  std::vector<std::vector<double>> x;
  std::vector<double> y;
  TallColumns Columns() const {
    TallColumns c;
    c.columns = x.size();
    for (std::size_t j = 0; j < x.size(); ++j) c.x[j] = x[j].data();
    c.y = y.data();
    c.rows = y.size();
    return c;
  }
};

Design RandomDesign(std::size_t rows, std::size_t columns, std::mt19937_64& random) {
  std::uniform_real_distribution<double> u(-2.0, 3.0);
  Design d;
  d.x.assign(columns, std::vector<double>(rows));
  d.y.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < columns; ++j) d.x[j][i] = j == 0 ? 1.0 : u(random);
    d.y[i] = u(random);
  }
  return d;
}

// The gram pass: U = X T, U^T U, U^T y and the sum of y; and the residual pass, each within
// 1e-13 of the sums' size (a thousand terms of rounding, 1e-16 each, in any order).
TEST(GramKernels, AreTheirSumsOnEveryTarget) {
  std::mt19937_64 random(3);
  for (const SimdTarget target : SupportedSimdTargets()) {
    const GramKernels& kernels = GramKernelsFor(target);
    for (std::size_t p = 1; p <= kMaxGramColumns; ++p) {
      for (const std::size_t n : kLengths) {
        const std::string where = std::string(SimdTargetName(target)) + " p " + std::to_string(p) +
                                  " n " + std::to_string(n);
        const Design d = RandomDesign(n, p, random);
        const TallColumns columns = d.Columns();
        std::vector<double> t(p * p, 0.0);  // upper triangular, column-major
        for (std::size_t j = 0; j < p; ++j) {
          for (std::size_t i = 0; i <= j; ++i) t[i + j * p] = 0.5 + 0.25 * (i + 2.0 * j);
        }
        for (const bool transform : {false, true}) {
          std::vector<double> gram(p * p), moment(p);
          double y_sum = 0.0;
          kernels.gram(columns, transform ? t.data() : nullptr, gram.data(), moment.data(), &y_sum);
          std::vector<LongDouble> g(p * p, 0.0L), m(p, 0.0L);
          LongDouble sum = 0.0L, size = 0.0L;
          for (std::size_t r = 0; r < n; ++r) {
            std::vector<LongDouble> u(p, 0.0L);
            for (std::size_t j = 0; j < p; ++j) {
              for (std::size_t i = 0; i < p; ++i) {
                const LongDouble tij = transform ? t[i + j * p] : (i == j ? 1.0L : 0.0L);
                u[j] += static_cast<LongDouble>(d.x[i][r]) * tij;
              }
            }
            for (std::size_t i = 0; i < p; ++i) {
              m[i] += u[i] * d.y[r];
              for (std::size_t j = 0; j < p; ++j) g[i + j * p] += u[i] * u[j];
              size += u[i] * u[i];
            }
            sum += d.y[r];
          }
          for (std::size_t k = 0; k < p * p; ++k) ExpectClose(gram[k], g[k], size, 1e-13, where);
          for (std::size_t k = 0; k < p; ++k) ExpectClose(moment[k], m[k], size, 1e-13, where);
          ExpectClose(y_sum, sum, static_cast<LongDouble>(n), 1e-13, where);
        }
        std::vector<double> c(p);
        for (std::size_t j = 0; j < p; ++j) c[j] = 0.3 - 0.2 * static_cast<double>(j);
        double rss = 0.0, total = 0.0;
        kernels.residuals(columns, c.data(), 0.4, &rss, &total);
        LongDouble e2 = 0.0L, d2 = 0.0L;
        for (std::size_t r = 0; r < n; ++r) {
          LongDouble e = d.y[r];
          for (std::size_t j = 0; j < p; ++j) e -= static_cast<LongDouble>(c[j]) * d.x[j][r];
          e2 += e * e;
          d2 += (d.y[r] - 0.4L) * (d.y[r] - 0.4L);
        }
        ExpectClose(rss, e2, static_cast<LongDouble>(n), 1e-13, where);
        ExpectClose(total, d2, static_cast<LongDouble>(n), 1e-13, where);
      }
    }
  }
}

// The influence pass against Cook's distances and hat values row by row in long double: the
// largest distance's row exactly (ties broken to the first), its value and h, and the largest
// h to 1e-12.
TEST(GramKernels, InfluenceIsTheLargestCooksDistanceOnEveryTarget) {
  std::mt19937_64 random(17);
  for (const SimdTarget target : SupportedSimdTargets()) {
    for (std::size_t p = 1; p <= kMaxGramColumns; ++p) {
      for (const std::size_t n : kLengths) {
        if (n <= p) continue;
        const std::string where = std::string(SimdTargetName(target)) + " p " + std::to_string(p) +
                                  " n " + std::to_string(n);
        const Design d = RandomDesign(n, p, random);
        const TallColumns columns = d.Columns();
        // Any symmetric positive G and any c: the pass does not know they came from a fit.
        std::vector<double> g(p * p), c(p);
        for (std::size_t a = 0; a < p; ++a) {
          c[a] = 0.2 * static_cast<double>(a) - 0.1;
          for (std::size_t b = 0; b < p; ++b)
            g[a + b * p] = (a == b ? 1.0 : 0.1) / (4.0 * static_cast<double>(n));
        }
        const double s2 = 0.7;
        const Influence got = GramKernelsFor(target).influence(columns, c.data(), g.data(), s2);
        std::size_t worst = 0;
        LongDouble worst_d = -1.0L, worst_h = 0.0L, max_h = 0.0L;
        for (std::size_t i = 0; i < n; ++i) {
          LongDouble e = d.y[i], h = 0.0L;
          for (std::size_t a = 0; a < p; ++a) {
            e -= static_cast<LongDouble>(c[a]) * d.x[a][i];
            for (std::size_t b = 0; b < p; ++b)
              h += static_cast<LongDouble>(d.x[a][i]) * g[a + b * p] * d.x[b][i];
          }
          const LongDouble cook = e * e * h / (p * s2 * (1.0L - h) * (1.0L - h));
          max_h = std::max(max_h, h);
          if (cook > worst_d) worst_d = cook, worst = i, worst_h = h;
        }
        EXPECT_EQ(got.worst, worst) << where;
        ExpectClose(got.worst_d, worst_d, 0.0L, 1e-12, where + " D");
        ExpectClose(got.worst_h, worst_h, 0.0L, 1e-12, where + " h");
        ExpectClose(got.max_h, max_h, 0.0L, 1e-12, where + " max h");
      }
    }
  }
}

// Rate observations of the size the fits meet: W 500-2500 psi, N 30-120 rev/min, R near a
// power law with 10 % scatter.
struct RateData {
  std::vector<double> r, ln_w, ln_n, inverse_n, inverse_w2;
  RateColumns Columns() const {
    return {r.data(), ln_w.data(), ln_n.data(), inverse_n.data(), inverse_w2.data(), r.size()};
  }
};

RateData RandomRates(std::size_t n, std::mt19937_64& random) {
  std::uniform_real_distribution<double> w(500.0, 2500.0), rpm(30.0, 120.0), scatter(0.9, 1.1);
  RateData d;
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w(random), ni = rpm(random);
    d.r.push_back(0.01 * std::pow(wi, 0.8) * std::pow(ni, 1.1) * scatter(random));
    d.ln_w.push_back(std::log(wi));
    d.ln_n.push_back(std::log(ni));
    d.inverse_n.push_back(1.0 / ni);
    d.inverse_w2.push_back(1.0 / (wi * wi));
  }
  return d;
}

// f of each law at one observation, in long double, from eqs 5.2, 3.19 and 3.21.
LongDouble LawAt(RateLaw law, const std::vector<LongDouble>& q, const RateData& d, std::size_t i) {
  const LongDouble ln_w = d.ln_w[i], ln_n = d.ln_n[i];
  switch (law) {
    case RateLaw::kPowerLaw:
      return std::exp(q[0] + q[1] * ln_w + q[2] * ln_n);
    case RateLaw::kCunningham:
      return std::exp(q[0] + q[1] * ln_w + ln_n);
    case RateLaw::kWarren:
      break;
  }
  return 1.0L / (std::exp(q[0]) * std::exp(-q[1] * ln_n) * d.inverse_w2[i] +
                 std::exp(q[2]) * d.inverse_n[i]);
}

LongDouble CostAt(RateLaw law, const std::vector<LongDouble>& q, const RateData& d) {
  LongDouble cost = 0.0L;
  for (std::size_t i = 0; i < d.r.size(); ++i) {
    const LongDouble r = d.r[i] - LawAt(law, q, d, i);
    cost += r * r;
  }
  return cost;
}

struct LawCase {
  RateLaw law;
  std::vector<double> q;
  const char* name;
};

const std::vector<LawCase> kLaws = {
    {RateLaw::kPowerLaw, {std::log(0.011), 0.79, 1.08}, "power law"},
    {RateLaw::kCunningham, {std::log(0.015), 0.81}, "Cunningham"},
    {RateLaw::kWarren, {13.1, 1.27, 2.0}, "Warren"}};

// A derivative of F at q by central differences with Richardson's step (4 D(h/2) - D(h)) / 3,
// in long double: the first along a, or the second along a and b. With h 1e-3 what is left
// is the h^4 term (h ln W to the fourth beside the value: below 1e-9 of the second
// derivatives in ln^2 W, 1e-12 for the first) and the rounding of long double over h^2
// (below 1e-12): a smaller h trades the first for the second in Warren's law.
template <typename F>
LongDouble First(const F& f, std::vector<LongDouble> q, std::size_t a) {
  const auto central = [&](LongDouble h) {
    std::vector<LongDouble> up = q, down = q;
    up[a] += h, down[a] -= h;
    return (f(up) - f(down)) / (2 * h);
  };
  constexpr LongDouble h = 1e-3L;
  return (4 * central(h / 2) - central(h)) / 3;
}

template <typename F>
LongDouble Second(const F& f, std::vector<LongDouble> q, std::size_t a, std::size_t b) {
  const auto central = [&](LongDouble h) {
    const auto at = [&](LongDouble da, LongDouble db) {
      std::vector<LongDouble> x = q;
      x[a] += da, x[b] += db;
      return f(x);
    };
    return (at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4 * h * h);
  };
  constexpr LongDouble h = 1e-3L;
  return (4 * central(h / 2) - central(h)) / 3;
}

// The cost to 1e-12 of itself against the laws in long double; J^T J and J^T r to 1e-9 of
// their largest entry and the Hessian of half the cost, J^T J + sum r d2r/dq2, to 3e-9 of it
// (the differences' own error in d2r/dq2, First and Second), with J and d2r/dq2 the central
// differences of f: none of them from the kernels' closed forms.
TEST(RateLawKernels, AreTheLawsSumsOnEveryTarget) {
  std::mt19937_64 random(5);
  for (const SimdTarget target : SupportedSimdTargets()) {
    for (const LawCase& c : kLaws) {
      for (const std::size_t n : kLengths) {
        const std::string where =
            std::string(SimdTargetName(target)) + " " + c.name + " n " + std::to_string(n);
        const RateData d = RandomRates(n, random);
        const std::size_t p = c.q.size();
        ASSERT_EQ(static_cast<int>(p), ParameterCount(c.law));
        std::vector<double> gram(p * p), gradient(p), hessian(p * p);
        const RateLawSums sums = RateLawKernelsFor(target).For(c.law);
        const double cost_only = sums(d.Columns(), c.q.data(), {});
        const double cost =
            sums(d.Columns(), c.q.data(), {gram.data(), gradient.data(), hessian.data()});
        std::vector<double> gram_alone(p * p), gradient_alone(p);
        sums(d.Columns(), c.q.data(), {gram_alone.data(), gradient_alone.data(), nullptr});
        // The same sums without the Hessian (the compiler may fuse their products otherwise).
        for (std::size_t k = 0; k < p * p; ++k)
          ExpectClose(gram_alone[k], gram[k], 0.0L, 1e-14, where + " J^T J alone");
        for (std::size_t k = 0; k < p; ++k)
          ExpectClose(gradient_alone[k], gradient[k], std::abs(gradient[0]), 1e-13,
                      where + " J^T r alone");
        const std::vector<LongDouble> q(c.q.begin(), c.q.end());
        ExpectClose(cost, CostAt(c.law, q, d), 0.0L, 1e-12, where + " cost");
        EXPECT_EQ(cost, cost_only) << where;
        std::vector<LongDouble> g(p, 0.0L), jj(p * p, 0.0L), hh(p * p, 0.0L);
        for (std::size_t i = 0; i < n; ++i) {
          const auto f = [&](const std::vector<LongDouble>& at) { return LawAt(c.law, at, d, i); };
          const LongDouble r = d.r[i] - f(q);
          std::vector<LongDouble> jacobian(p);
          for (std::size_t a = 0; a < p; ++a) jacobian[a] = -First(f, q, a);
          for (std::size_t a = 0; a < p; ++a) {
            g[a] += jacobian[a] * r;
            for (std::size_t b = 0; b < p; ++b) jj[a + b * p] += jacobian[a] * jacobian[b];
          }
        }
        const auto cost_at = [&](const std::vector<LongDouble>& at) {
          return CostAt(c.law, at, d);
        };
        for (std::size_t a = 0; a < p; ++a) {
          for (std::size_t b = 0; b < p; ++b) hh[a + b * p] = Second(cost_at, q, a, b) / 2;
        }
        LongDouble largest = 0.0L, largest_g = 0.0L;
        for (const LongDouble v : jj) largest = std::max(largest, std::abs(v));
        for (const LongDouble v : g) largest_g = std::max(largest_g, std::abs(v));
        for (std::size_t k = 0; k < p * p; ++k) {
          ExpectClose(gram[k], jj[k], largest, 1e-9, where + " J^T J");
          ExpectClose(hessian[k], hh[k], largest, 3e-9, where + " Hessian");
        }
        for (std::size_t k = 0; k < p; ++k)
          ExpectClose(gradient[k], g[k], largest_g, 1e-9, where + " J^T r");
      }
    }
  }
}

// A trial step far off puts e^x beyond its range: the pass is libm's there, its overflow an
// infinite cost on every target (the solver refuses the step), not a clamped finite one.
TEST(RateLawKernels, AnOverflowingStepCostsInfinityOnEveryTarget) {
  std::mt19937_64 random(9);
  const RateData d = RandomRates(37, random);
  const std::vector<double> q = {700.0, 0.8, 1.1};
  for (const SimdTarget target : SupportedSimdTargets()) {
    const double cost = RateLawKernelsFor(target).power_law(d.Columns(), q.data(), {});
    EXPECT_TRUE(std::isinf(cost)) << SimdTargetName(target) << " " << cost;
    const std::vector<double> under = {-800.0, 0.8, 1.1};
    const double all_r = RateLawKernelsFor(target).power_law(d.Columns(), under.data(), {});
    LongDouble r2 = 0.0L;
    for (const double r : d.r) r2 += static_cast<LongDouble>(r) * r;
    ExpectClose(all_r, r2, 0.0L, 1e-13, std::string(SimdTargetName(target)) + " underflow");
  }
}

// Data that want R = N / c (Warren's a / N^b W^2 term absent, as the auger log of
// ../shared/data/public/diggs-geotech-mwd wants it): the term vanishes along a direction the
// cost barely sees, its parameters run off, and the fit must still reach the form's best,
// R = k N by least squares in closed form (k = sum R N / sum N^2), to 1e-9 of R^2, saying
// that its parameters are not determined. With the step judged beside |q| as a whole, the
// run-off parameters made c's steps look small and the fit stopped at R^2 -2.7 on that log.
TEST(FitRateForms, WarrensFormReachesItsBestWhereATermVanishes) {
  RateSample s;
  for (int i = 0; i < 200; ++i) {
    const double w = 20.0 + 3.0 * (i % 17), n = 30.0 + (i * 7 % 40);
    s.w.push_back(w), s.n.push_back(n), s.ln_w.push_back(std::log(w)),
        s.ln_n.push_back(std::log(n));
    s.r.push_back(n / 3.0 * (1.0 + 0.2 * std::sin(0.9 * i)) * std::pow(w / 40.0, -0.8));
  }
  const RateForms forms =
      FitRateForms(s, {{"ln_K", 0.0, 0.1, 1}, {"x", -0.8, 0.1, 1}, Estimate{"y", 1.0, 0.1, 1}});
  const LawFit& warren = forms.alternatives.at(2);
  ASSERT_TRUE(warren.ok()) << warren.skipped;
  double rn = 0.0, nn = 0.0, mean = 0.0;
  for (std::size_t i = 0; i < s.r.size(); ++i)
    rn += s.r[i] * s.n[i], nn += s.n[i] * s.n[i], mean += s.r[i];
  mean /= static_cast<double>(s.r.size());
  const double k = rn / nn;
  double rss = 0.0, total = 0.0;
  for (std::size_t i = 0; i < s.r.size(); ++i) {
    rss += std::pow(s.r[i] - k * s.n[i], 2), total += std::pow(s.r[i] - mean, 2);
  }
  EXPECT_NEAR(warren.r2, 1.0 - rss / total, 1e-9);
  ASSERT_EQ(warren.notes.size(), 1u);
  EXPECT_NE(warren.notes[0].find("not determined"), std::string::npos) << warren.notes[0];
}

}  // namespace
}  // namespace drillkit::regression
