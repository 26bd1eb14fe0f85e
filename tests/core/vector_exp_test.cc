#include "core/vector_exp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace drillkit {
namespace {

// Against libm's exp (glibc's is within 1 ulp of e^x): 200,000 uniform x over the range the
// lanes take, the ends of that range, and the values beyond it that libm itself gives (its
// overflow, subnormals, 0, NaN and infinities, to the bit), on every target this CPU runs, at
// lengths that leave every tail. Within 2 ulp: the Taylor remainder is below 5e-18 relative,
// the rest is the rounding of 13 multiply-adds on a number of at most 1.5 and one product.
TEST(ExpInPlace, IsLibmsExpWithinTwoUlpOnEveryTarget) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-708.0, 709.0);
  std::vector<double> x;
  for (int k = 0; k < 200000; ++k) x.push_back(uniform(random));
  for (const double edge : {-708.0, 709.0, 0.0, -0.0, 1e-300, -1e-300, 0.5, -0.5, 1.0, 700.3})
    x.push_back(edge);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (const double beyond : {-708.5, -720.0, -745.0, -746.0, 709.5, 709.78, 710.0, kInfinity,
                              -kInfinity, std::numeric_limits<double>::quiet_NaN()})
    x.push_back(beyond);
  for (const SimdTarget target : SupportedSimdTargets()) {
    for (const std::size_t length : {x.size(), x.size() - 1, x.size() - 3, std::size_t{5}}) {
      std::vector<double> e(x.begin(), x.begin() + static_cast<long>(length));
      ExpInPlace(e, target);
      double worst_ulp = 0.0;
      for (std::size_t k = 0; k < length; ++k) {
        const double truth = std::exp(x[k]);
        if (!(x[k] >= -708.0 && x[k] <= 709.0)) {
          // libm's own, to the bit (NaN as NaN).
          if (std::isnan(truth)) {
            EXPECT_TRUE(std::isnan(e[k])) << x[k];
          } else {
            EXPECT_EQ(e[k], truth) << x[k];
          }
          continue;
        }
        const double ulp = std::nextafter(truth, kInfinity) - truth;
        worst_ulp = std::max(worst_ulp, std::abs(e[k] - truth) / ulp);
      }
      EXPECT_LE(worst_ulp, 2.0) << SimdTargetName(target) << " length " << length;
    }
  }
}

// Against libm's log (glibc's is within 1 ulp): 200,000 x log-uniform over the normal
// positive numbers, 100,000 uniform about 1 (where ln x is small and its relative error
// shows), the ends of the range and the powers of two, and what libm itself gives beyond it
// (subnormals, 0, negatives, infinities, NaN: to the bit), on every target this CPU runs, at
// lengths that leave every tail. Within 2 ulp: the series' remainder is below 1e-18 of ln m,
// s = (m - 1) / (m + 1) carries one rounding of the sum and one of the quotient, and e ln 2 is
// exact in its first part.
TEST(LogInPlace, IsLibmsLogWithinTwoUlpOnEveryTarget) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> exponent(-1021.0, 1023.0), near_one(0.5, 2.0);
  std::vector<double> x;
  for (int k = 0; k < 200000; ++k) x.push_back(std::exp2(exponent(random)));
  for (int k = 0; k < 100000; ++k) x.push_back(near_one(random));
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (const double edge : {std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                            1.0, 2.0, 0.5, std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0),
                            1.4142135623730951, 1.4142135623730949, 0.7071067811865476})
    x.push_back(edge);
  for (int e = -1022; e <= 1023; e += 37) x.push_back(std::ldexp(1.0, e));
  for (const double beyond : {0.0, -0.0, -1.0, 4.9e-324, 1e-310, kInfinity, -kInfinity,
                              std::numeric_limits<double>::quiet_NaN()})
    x.push_back(beyond);
  for (const SimdTarget target : SupportedSimdTargets()) {
    for (const std::size_t length : {x.size(), x.size() - 1, x.size() - 3, std::size_t{5}}) {
      std::vector<double> l(x.begin(), x.begin() + static_cast<long>(length));
      LogInPlace(l, target);
      double worst_ulp = 0.0;
      for (std::size_t k = 0; k < length; ++k) {
        const double truth = std::log(x[k]);
        if (!(x[k] >= std::numeric_limits<double>::min() &&
              x[k] <= std::numeric_limits<double>::max())) {
          if (std::isnan(truth)) {
            EXPECT_TRUE(std::isnan(l[k])) << x[k];
          } else {
            EXPECT_EQ(l[k], truth) << x[k];
          }
          continue;
        }
        if (truth == 0.0) {
          EXPECT_EQ(l[k], 0.0);
          continue;
        }
        const double ulp = std::nextafter(std::abs(truth), kInfinity) - std::abs(truth);
        worst_ulp = std::max(worst_ulp, std::abs(l[k] - truth) / ulp);
      }
      EXPECT_LE(worst_ulp, 2.0) << SimdTargetName(target) << " length " << length;
    }
  }
}

// An element's log is the same to the bit wherever it lies: logged with the whole column,
// or with a part of it that starts and ends anywhere (a tail shorter than a vector, a vector
// shared with a zero, a NaN or a subnormal).
TEST(LogInPlace, AnElementsLogDependsOnItsValueAlone) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> value(1e-3, 1e6);
  std::vector<double> x;
  for (int k = 0; k < 1000; ++k) x.push_back(value(random));
  for (const std::size_t at : {3, 17, 18, 100, 333, 334, 335, 901})
    x[at] = at % 3 == 0 ? 0.0 : at % 3 == 1 ? std::nan("") : 1e-310;
  for (const SimdTarget target : SupportedSimdTargets()) {
    std::vector<double> whole = x;
    LogInPlace(whole, target);
    for (std::size_t first = 0; first < 20; ++first) {
      for (const std::size_t length : {1, 2, 5, 7, 9, 15, 63, 500}) {
        std::vector<double> part(x.begin() + static_cast<long>(first),
                                 x.begin() + static_cast<long>(first + length));
        LogInPlace(part, target);
        for (std::size_t k = 0; k < length; ++k) {
          const double expected = whole[first + k];
          if (std::isnan(expected)) {
            EXPECT_TRUE(std::isnan(part[k]));
          } else {
            EXPECT_EQ(part[k], expected) << SimdTargetName(target) << " at " << first + k;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace drillkit
