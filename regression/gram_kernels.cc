#include "regression/gram_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/vector_lanes.h"

namespace drillkit::regression {
namespace {

template <std::size_t L>
[[gnu::always_inline]] inline double LaneSum(const Vector<L>& v) {
  double total = 0.0;
  for (std::size_t i = 0; i < L; ++i) total += v[i];
  return total;
}

// L rows of the design and y, from `at`: a full vector, or the last rows with the lanes past
// them zero.
template <std::size_t P, std::size_t L>
[[gnu::always_inline]] inline void LoadRows(const TallColumns& d,
                                            std::size_t at,
                                            Vector<L>* x,
                                            Vector<L>& y) {
  if (at + L <= d.rows) {
    for (std::size_t j = 0; j < P; ++j) Load<L>(x[j], d.x[j] + at);
    Load<L>(y, d.y + at);
    return;
  }
  for (std::size_t j = 0; j < P; ++j) x[j] = Vector<L>{};
  y = Vector<L>{};
  for (std::size_t i = 0; at + i < d.rows; ++i) {
    for (std::size_t j = 0; j < P; ++j) x[j][i] = d.x[j][at + i];
    y[i] = d.y[at + i];
  }
}

template <std::size_t P, std::size_t L, bool kTransform>
[[gnu::always_inline]] inline void GramLanes(
    const TallColumns& d, const double* t, double* gram, double* moment, double* y_sum) {
  Vector<L> g[P * (P + 1) / 2]{}, m[P]{}, sum{};
  for (std::size_t at = 0; at < d.rows; at += L) {
    Vector<L> x[P], y;
    LoadRows<P, L>(d, at, x, y);  // zero lanes past the end add nothing
    Vector<L> u[P];
    for (std::size_t j = 0; j < P; ++j) {
      if constexpr (kTransform) {
        u[j] = x[0] * t[j * P];
        for (std::size_t i = 1; i <= j; ++i) u[j] += x[i] * t[i + j * P];
      } else {
        u[j] = x[j];
      }
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < P; ++i) {
      m[i] += u[i] * y;
      for (std::size_t j = 0; j <= i; ++j) g[k++] += u[i] * u[j];
    }
    sum += y;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < P; ++i) {
    moment[i] = LaneSum<L>(m[i]);
    for (std::size_t j = 0; j <= i; ++j) gram[i + j * P] = gram[j + i * P] = LaneSum<L>(g[k++]);
  }
  *y_sum = LaneSum<L>(sum);
}

template <std::size_t P, std::size_t L>
[[gnu::always_inline]] inline void ResidualLanes(
    const TallColumns& d, const double* c, double mean, double* rss, double* total) {
  Vector<L> e2{}, d2{};
  for (std::size_t at = 0; at < d.rows; at += L) {
    Vector<L> x[P], y;
    LoadRows<P, L>(d, at, x, y);
    Vector<L> e = y;
    for (std::size_t j = 0; j < P; ++j) e -= c[j] * x[j];
    Vector<L> from_mean = y - mean;
    if (at + L > d.rows) {
      for (std::size_t i = d.rows - at; i < L; ++i) e[i] = from_mean[i] = 0.0;
    }
    e2 += e * e;
    d2 += from_mean * from_mean;
  }
  *rss = LaneSum<L>(e2);
  *total = LaneSum<L>(d2);
}

template <std::size_t P, std::size_t L>
[[gnu::always_inline]] inline Influence InfluenceLanes(const TallColumns& d,
                                                       const double* c,
                                                       const double* g,
                                                       double s2) {
  using Mask = drillkit::Mask<L>;
  const double scale = 1.0 / (static_cast<double>(P) * s2);
  Vector<L> best_d = Vector<L>{} - 1.0, best_at{}, best_h{}, max_h{};
  Vector<L> index;
  for (std::size_t i = 0; i < L; ++i) index[i] = static_cast<double>(i);
  for (std::size_t at = 0; at < d.rows; at += L, index += static_cast<double>(L)) {
    Vector<L> x[P], y;
    LoadRows<P, L>(d, at, x, y);
    Vector<L> e = y, h{};
    for (std::size_t a = 0; a < P; ++a) {
      e -= c[a] * x[a];
      Vector<L> row = g[a * P] * x[0];
      for (std::size_t b = 1; b < P; ++b) row += g[b + a * P] * x[b];
      h += x[a] * row;
    }
    const Vector<L> one_less = 1.0 - h;
    Vector<L> cook = e * e * h * scale / (one_less * one_less);
    if (at + L > d.rows) {
      for (std::size_t i = d.rows - at; i < L; ++i) cook[i] = -INFINITY, h[i] = -INFINITY;
    }
    const Mask larger = cook > best_d;
    best_d = larger ? cook : best_d;
    best_at = larger ? index : best_at;
    best_h = larger ? h : best_h;
    max_h = h > max_h ? h : max_h;
  }
  // Across the lanes: the largest, and of equals the first row (as one pass in order keeps).
  Influence out;
  double first_at = INFINITY;
  for (std::size_t i = 0; i < L; ++i) {
    out.max_h = std::max(out.max_h, max_h[i]);
    if (best_d[i] > out.worst_d ||
        (best_d[i] == out.worst_d && best_at[i] < first_at && best_d[i] > -1.0)) {
      out.worst_d = best_d[i], first_at = best_at[i], out.worst_h = best_h[i];
    }
  }
  out.worst = std::isfinite(first_at) ? static_cast<std::size_t>(first_at) : 0;
  return out;
}

template <std::size_t P, std::size_t L>
[[gnu::always_inline]] inline void GramOf(
    const TallColumns& d, const double* t, double* gram, double* moment, double* y_sum) {
  if (t != nullptr) {
    GramLanes<P, L, true>(d, t, gram, moment, y_sum);
  } else {
    GramLanes<P, L, false>(d, t, gram, moment, y_sum);
  }
}

// Each pass for P columns, called by ByColumns with the design's own number of them.
template <std::size_t P, std::size_t L>
struct GramPass {
  [[gnu::always_inline]] static void Run(
      const TallColumns& d, const double* t, double* gram, double* moment, double* y_sum) {
    GramOf<P, L>(d, t, gram, moment, y_sum);
  }
};
template <std::size_t P, std::size_t L>
struct ResidualPass {
  [[gnu::always_inline]] static void Run(
      const TallColumns& d, const double* c, double mean, double* rss, double* total) {
    ResidualLanes<P, L>(d, c, mean, rss, total);
  }
};
template <std::size_t P, std::size_t L>
struct InfluencePass {
  [[gnu::always_inline]] static Influence Run(const TallColumns& d,
                                              const double* c,
                                              const double* g,
                                              double s2) {
    return InfluenceLanes<P, L>(d, c, g, s2);
  }
};

template <template <std::size_t, std::size_t> class Pass, std::size_t L, typename... Args>
[[gnu::always_inline]] inline auto ByColumns(const TallColumns& d, Args... args) {
  switch (d.columns) {
    case 1:
      return Pass<1, L>::Run(d, args...);
    case 2:
      return Pass<2, L>::Run(d, args...);
    case 3:
      return Pass<3, L>::Run(d, args...);
    default:
      return Pass<4, L>::Run(d, args...);
  }
}

// Each target's passes and their set, as rate_law_kernels.cc makes its own.
#define DRILLKIT_GRAM_KERNELS(suffix, attribute, lanes)                                         \
  attribute void Gram##suffix(const TallColumns& d, const double* t, double* g, double* m,      \
                              double* s) {                                                      \
    ByColumns<GramPass, lanes>(d, t, g, m, s);                                                  \
  }                                                                                             \
  attribute void Residuals##suffix(const TallColumns& d, const double* c, double y, double* r,  \
                                   double* t) {                                                 \
    ByColumns<ResidualPass, lanes>(d, c, y, r, t);                                              \
  }                                                                                             \
  attribute Influence Influence##suffix(const TallColumns& d, const double* c, const double* g, \
                                        double s2) {                                            \
    return ByColumns<InfluencePass, lanes>(d, c, g, s2);                                        \
  }                                                                                             \
  constexpr GramKernels k##suffix{SimdTarget::k##suffix, Gram##suffix, Residuals##suffix,       \
                                  Influence##suffix};

DRILLKIT_GRAM_KERNELS(Baseline, , 2)
#if defined(__x86_64__)
DRILLKIT_GRAM_KERNELS(Avx2, [[gnu::target("avx2,fma")]], 4)
DRILLKIT_GRAM_KERNELS(Avx512, [[gnu::target("avx512f")]], 8)
#endif
#undef DRILLKIT_GRAM_KERNELS

}  // namespace

const GramKernels& GramKernelsFor(SimdTarget target) {
  return SelectKernels(target, kBaseline, DRILLKIT_X86(&kAvx2), DRILLKIT_X86(&kAvx512));
}

const GramKernels& ActiveGramKernels() {
  static const GramKernels& kernels = GramKernelsFor(ActiveSimdTarget());
  return kernels;
}

}  // namespace drillkit::regression
