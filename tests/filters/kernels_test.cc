// Every vector target this CPU runs against the scalar paths it replaces: the decimator's
// block products against the cascade run sample by sample (SosFilter, one output kept in
// factor) and the FIR's correlation against FirFilter::Process, both within 1e-12 of the
// signal's scale. The targets differ from those sums only by rounding (fused multiply-adds,
// the partial sums' order): a few units in the last place of each term, far inside 1e-12
// at these lengths (at most a few hundred terms of magnitude <= the signal's).
#include "filters/kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/simd.h"
#include "filters/decimator.h"
#include "filters/fir.h"
#include "filters/iir.h"

namespace drillkit::filters {
namespace {

constexpr double kRelative = 1e-12;

// A signal with a level, a slow swing and noise, so that every weight matters.
std::vector<double> Signal(std::size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 50.0);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = 1500.0 + 400.0 * std::sin(0.003 * static_cast<double>(k)) + noise(random);
  return x;
}

double Scale(const std::vector<double>& x) {
  double largest = 0.0;
  for (const double v : x) largest = std::max(largest, std::abs(v));
  return largest;
}

std::string Name(SimdTarget target) {
  return std::string(SimdTargetName(target));
}

struct Cascade {
  int order;
  int factor;
  double cutoff_hz;
  double rate_hz;
};

// The thesis's chains (section 5.1 from 100 Hz and from 1 kHz, section 6.2's 4th order to
// 200 Hz), and orders and factors that leave part-filled vectors on every target.
const Cascade kCascades[] = {{2, 10, 3.6, 100.0}, {2, 100, 3.6, 1000.0}, {4, 5, 50.0, 1000.0},
                             {6, 7, 3.0, 100.0},  {12, 3, 5.0, 100.0},   {1, 4, 8.0, 100.0},
                             {20, 2, 10.0, 100.0}};

TEST(FilterKernels, DecimatorEqualsTheCascadeSampleBySampleOnEveryTarget) {
  for (const Cascade& cascade : kCascades) {
    const SosCoefficients sos =
        ButterworthLowPass(cascade.order, cascade.cutoff_hz, cascade.rate_hz);
    const std::vector<double> x = Signal(20011, static_cast<unsigned>(cascade.order));
    SosFilter reference(sos);
    std::vector<double> every;
    for (const double v : x) every.push_back(reference.Process(v));
    std::vector<double> kept;
    const auto factor = static_cast<std::size_t>(cascade.factor);
    for (std::size_t k = factor - 1; k < every.size(); k += factor) kept.push_back(every[k]);
    for (const SimdTarget target : SupportedSimdTargets()) {
      SCOPED_TRACE(Name(target) + ", order " + std::to_string(cascade.order) + ", factor " +
                   std::to_string(cascade.factor));
      Decimator decimator(cascade.factor, sos, cascade.rate_hz, KernelsFor(target));
      std::vector<double> out;
      // Blocks of awkward sizes, so that inputs carry over between calls.
      for (std::size_t at = 0; at < x.size(); at += 997) {
        const std::size_t count = std::min<std::size_t>(997, x.size() - at);
        decimator.ProcessBlock(std::span<const double>(x.data() + at, count), out);
      }
      ASSERT_EQ(out.size(), kept.size());
      double worst = 0.0;
      for (std::size_t k = 0; k < out.size(); ++k)
        worst = std::max(worst, std::abs(out[k] - kept[k]));
      EXPECT_LE(worst, kRelative * Scale(x));
    }
  }
}

TEST(FilterKernels, FirEqualsDirectFormOnEveryTarget) {
  for (const int order : {32, 7, 1, 100}) {
    const std::vector<double> taps = FirLowPass(order, 0.8, 10.0);
    const std::vector<double> x = Signal(5003, static_cast<unsigned>(order));
    FirFilter reference(taps);
    std::vector<double> direct;
    for (const double v : x) direct.push_back(reference.Process(v));
    for (const SimdTarget target : SupportedSimdTargets()) {
      SCOPED_TRACE(Name(target) + ", order " + std::to_string(order));
      FirFilter fir(taps, KernelsFor(target));
      std::vector<double> out(x.size());
      // Block sizes from 1 up, so that every remainder of the lanes is taken.
      std::size_t at = 0;
      for (std::size_t count = 1; at < x.size(); ++count) {
        count = std::min(count, x.size() - at);
        fir.ProcessBlock(std::span<const double>(x.data() + at, count),
                         std::span<double>(out.data() + at, count));
        at += count;
      }
      double worst = 0.0;
      for (std::size_t k = 0; k < out.size(); ++k)
        worst = std::max(worst, std::abs(out[k] - direct[k]));
      EXPECT_LE(worst, kRelative * Scale(x));
    }
  }
}

// The baseline is always there; the active target is one the CPU runs, the widest unless
// DRILLKIT_SIMD chose; a target the CPU lacks is refused by name.
TEST(FilterKernels, TheActiveTargetIsOneTheCpuRuns) {
  const std::vector<SimdTarget> supported = SupportedSimdTargets();
  ASSERT_FALSE(supported.empty());
  EXPECT_EQ(supported.front(), SimdTarget::kBaseline);
  EXPECT_NE(std::find(supported.begin(), supported.end(), ActiveSimdTarget()), supported.end());
  EXPECT_EQ(ActiveKernels().target, ActiveSimdTarget());
  for (const SimdTarget target : {SimdTarget::kAvx2, SimdTarget::kAvx512}) {
    if (std::find(supported.begin(), supported.end(), target) != supported.end()) {
      EXPECT_EQ(KernelsFor(target).target, target);
    } else {
      EXPECT_THROW(KernelsFor(target), Error);
    }
  }
}

}  // namespace
}  // namespace drillkit::filters
