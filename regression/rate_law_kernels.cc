#include "regression/rate_law_kernels.h"

#include <cmath>
#include <cstring>

#include "core/exp_lanes.h"

namespace drillkit::regression {
namespace {

// L observations in vector lanes.
template <std::size_t L>
struct Lanes {
  Vector<L> r, ln_w, ln_n, inverse_n, inverse_w2;
};

// e^v in every lane: when `kExact` libm's where v is outside [-708, 709] (ExpInLanes), or
// else ExpInsideInLanes's, such a lane marked in `outside`.
template <std::size_t L, bool kExact>
[[gnu::always_inline]] inline void Exp(Vector<L>& v, Mask<L>& outside) {
  if constexpr (kExact) {
    ExpInLanes<L>(v);
  } else {
    ExpInsideInLanes<L>(v, outside);
  }
}

// How much a pass gives: the cost; with J^T J and J^T r; and with the Hessian as well.
enum Order { kCost, kFirst, kSecond };

// Each law gives, for L observations, its Row: f, and from kFirst the residuals' Jacobian
// dr/dq = -df/dq column by column (with what its Hessian needs besides); and the row's share
// of the Hessian of half the cost, J_i J_j + r d2r/dq_i dq_j, j <= i, packed row by row.
// R = e^(q0 + q1 ln W + q2 ln N): the power law of eq 5.2 (kP 3), or Cunningham's eq 3.19
// with N's exponent 1 (kP 2, q0 = ln c).
template <int P>
struct ExpLaw {
  static constexpr int kP = P;
  static constexpr bool kInverses = false;  // reads no 1/N, 1/W^2
  template <std::size_t L>
  struct Row {
    Vector<L> f, j[kP];
  };
  static void Prepare(const double* q, double* prepared) {
    for (int i = 0; i < kP; ++i) prepared[i] = q[i];
  }
  template <std::size_t L, Order kOrder, bool kExact>
  [[gnu::always_inline]] static void Eval(const double* q,
                                          const Lanes<L>& x,
                                          Row<L>& row,
                                          Mask<L>& outside) {
    row.f = q[0] + q[1] * x.ln_w;
    if constexpr (kP == 3) {
      row.f += q[2] * x.ln_n;
    } else {
      row.f += x.ln_n;
    }
    Exp<L, kExact>(row.f, outside);
    if constexpr (kOrder >= kFirst) {
      row.j[0] = -row.f;
      row.j[1] = -row.f * x.ln_w;
      if constexpr (kP == 3) row.j[2] = -row.f * x.ln_n;
    }
  }
  // d2r/dq_i dq_j = -f z_i z_j = J_i z_j with z = (1, ln W, ln N), so the share is
  // J_i (J_j + r z_j).
  template <std::size_t L>
  [[gnu::always_inline]] static void Hessian(const Lanes<L>& x,
                                             const Row<L>& row,
                                             const Vector<L>& r,
                                             Vector<L>* h) {
    const Vector<L> rz[3] = {r, r * x.ln_w, r * x.ln_n};
    int k = 0;
    for (int i = 0; i < kP; ++i) {
      for (int j = 0; j <= i; ++j) h[k++] = row.j[i] * (row.j[j] + rz[j]);
    }
  }
};
using PowerLaw = ExpLaw<3>;
using Cunningham = ExpLaw<2>;

struct Warren {
  static constexpr int kP = 3;
  static constexpr bool kInverses = true;
  // f = 1 / D, D = A + C, A = e^q0 W^-2 N^-q1, C = e^q2 / N, and f^2, A ln N besides.
  template <std::size_t L>
  struct Row {
    Vector<L> f, j[kP], f2, a, a_ln_n, c;
  };
  // q with e^q0 and e^q2 after it, taken once a pass (libm's exp is not hoisted out of the
  // loop by the compiler).
  static void Prepare(const double* q, double* prepared) {
    for (int i = 0; i < kP; ++i) prepared[i] = q[i];
    prepared[3] = std::exp(q[0]);
    prepared[4] = std::exp(q[2]);
  }
  // With D_i = dD/dq_i (A, -A ln N, C): dr/dq_i = f^2 D_i.
  template <std::size_t L, Order kOrder, bool kExact>
  [[gnu::always_inline]] static void Eval(const double* q,
                                          const Lanes<L>& x,
                                          Row<L>& row,
                                          Mask<L>& outside) {
    row.a = -q[1] * x.ln_n;
    Exp<L, kExact>(row.a, outside);
    row.a *= q[3] * x.inverse_w2;
    row.c = q[4] * x.inverse_n;
    row.f = 1.0 / (row.a + row.c);
    if constexpr (kOrder >= kFirst) {
      row.f2 = row.f * row.f;
      row.a_ln_n = row.a * x.ln_n;
      row.j[0] = row.a * row.f2;
      row.j[1] = -row.a_ln_n * row.f2;
      row.j[2] = row.c * row.f2;
    }
  }
  // d2r/dq_i dq_j = f^2 (D_ij - 2 f D_i D_j) with D_00 = A, D_10 = -A ln N, D_11 = A ln^2 N,
  // D_22 = C and D_20 = D_21 = 0, so the share J_i J_j + r d2r/dq_i dq_j is
  // J_i D_j f (f - 2 r) + r f^2 D_ij.
  template <std::size_t L>
  [[gnu::always_inline]] static void Hessian(const Lanes<L>& x,
                                             const Row<L>& row,
                                             const Vector<L>& r,
                                             Vector<L>* h) {
    const Vector<L>* j = row.j;
    const Vector<L> g = row.f * (row.f - 2.0 * r), rf2 = r * row.f2;
    const Vector<L> k[3] = {g * row.a, -g * row.a_ln_n, g * row.c};
    h[0] = j[0] * k[0] + rf2 * row.a;
    h[1] = j[1] * k[0] - rf2 * row.a_ln_n;
    h[2] = j[1] * k[1] + rf2 * row.a_ln_n * x.ln_n;
    h[3] = j[2] * k[0], h[4] = j[2] * k[1];
    h[5] = j[2] * k[2] + rf2 * row.c;
  }
};

// The running sums of a pass, lane by lane.
template <std::size_t L, int P>
struct Sums {
  Vector<L> cost{}, gradient[P]{}, gram[P * (P + 1) / 2]{}, hessian[P * (P + 1) / 2]{};
  Mask<L> outside{};
};

// Adds L observations; in the tail, those of a lane with weight 0 add nothing.
template <typename Law, std::size_t L, Order kOrder, bool kExact, bool kTail>
[[gnu::always_inline]] inline void Add(const double* q,
                                       const Lanes<L>& x,
                                       const Vector<L>& weight,
                                       Sums<L, Law::kP>& s) {
  constexpr int kPacked = Law::kP * (Law::kP + 1) / 2;
  typename Law::template Row<L> row;
  Law::template Eval<L, kOrder, kExact>(q, x, row, s.outside);
  Vector<L> r = x.r - row.f;
  if constexpr (kTail) {
    r *= weight;
    for (int i = 0; i < Law::kP && kOrder >= kFirst; ++i) row.j[i] *= weight;
  }
  s.cost += r * r;
  if constexpr (kOrder >= kFirst) {
    Vector<L> h[kPacked];
    if constexpr (kOrder == kSecond) Law::template Hessian<L>(x, row, r, h);
    int k = 0;
    for (int i = 0; i < Law::kP; ++i) {
      s.gradient[i] += row.j[i] * r;
      for (int j = 0; j <= i; ++j, ++k) {
        s.gram[k] += row.j[i] * row.j[j];
        if constexpr (kOrder == kSecond) s.hessian[k] += h[k];
      }
    }
  }
}

template <std::size_t L>
[[gnu::always_inline]] inline double LaneSum(const Vector<L>& v) {
  double total = 0.0;
  for (std::size_t i = 0; i < L; ++i) total += v[i];
  return total;
}

// A packed sum into a full p x p column-major matrix.
template <std::size_t L, int P>
[[gnu::always_inline]] inline void Unpack(const Vector<L>* packed, double* full) {
  int m = 0;
  for (int i = 0; i < P; ++i) {
    for (int j = 0; j <= i; ++j) full[i + j * P] = full[j + i * P] = LaneSum<L>(packed[m++]);
  }
}

template <typename Law, std::size_t L, Order kOrder, bool kExact>
[[gnu::always_inline]] inline double SumsLanes(const RateColumns& c,
                                               const double* q_given,
                                               const RateLawPass& out,
                                               bool& outside) {
  Sums<L, Law::kP> s;
  double prepared[5];
  Law::Prepare(q_given, prepared);
  const double* q = prepared;
  const Vector<L> one = Vector<L>{} + 1.0;
  std::size_t k = 0;
  for (; k + L <= c.size; k += L) {
    Lanes<L> x;
    Load<L>(x.r, c.r + k);
    Load<L>(x.ln_w, c.ln_w + k);
    Load<L>(x.ln_n, c.ln_n + k);
    if constexpr (Law::kInverses) {
      Load<L>(x.inverse_n, c.inverse_n + k);
      Load<L>(x.inverse_w2, c.inverse_w2 + k);
    }
    Add<Law, L, kOrder, kExact, false>(q, x, one, s);
  }
  if (k < c.size) {
    // The last observations in the first lanes; the others hold a harmless W = N = 1, R = 0,
    // weighted 0.
    Lanes<L> x{{}, {}, {}, one, one};
    Vector<L> weight{};
    for (std::size_t i = 0; k + i < c.size; ++i) {
      x.r[i] = c.r[k + i];
      x.ln_w[i] = c.ln_w[k + i];
      x.ln_n[i] = c.ln_n[k + i];
      if constexpr (Law::kInverses) {
        x.inverse_n[i] = c.inverse_n[k + i];
        x.inverse_w2[i] = c.inverse_w2[k + i];
      }
      weight[i] = 1.0;
    }
    Add<Law, L, kOrder, kExact, true>(q, x, weight, s);
  }
  if constexpr (kOrder >= kFirst) {
    for (int i = 0; i < Law::kP; ++i) out.gradient[i] = LaneSum<L>(s.gradient[i]);
    Unpack<L, Law::kP>(s.gram, out.gram);
  }
  if constexpr (kOrder == kSecond) Unpack<L, Law::kP>(s.hessian, out.hessian);
  outside = AnyLane<L>(s.outside);
  return LaneSum<L>(s.cost);
}

template <typename Law, std::size_t L, bool kExact>
[[gnu::always_inline]] inline double OrderOf(const RateColumns& c,
                                             const double* q,
                                             const RateLawPass& out,
                                             bool& outside) {
  if (out.hessian != nullptr) return SumsLanes<Law, L, kSecond, kExact>(c, q, out, outside);
  if (out.gram != nullptr) return SumsLanes<Law, L, kFirst, kExact>(c, q, out, outside);
  return SumsLanes<Law, L, kCost, kExact>(c, q, out, outside);
}

template <typename Law, std::size_t L>
[[gnu::always_inline]] inline double Dispatch(const RateColumns& c,
                                              const double* q,
                                              const RateLawPass& out) {
  // The pass with the fast e^x, and again with libm's where an argument was beyond its range
  // (a trial step far off: the sums then are libm's, overflow and all).
  bool outside = false;
  const double cost = OrderOf<Law, L, false>(c, q, out, outside);
  if (!outside) return cost;
  return OrderOf<Law, L, true>(c, q, out, outside);
}

#define DRILLKIT_RATE_LAW_KERNELS(suffix, attribute, lanes)                                        \
  attribute double PowerLaw##suffix(const RateColumns& c, const double* q,                         \
                                    const RateLawPass& out) {                                      \
    return Dispatch<PowerLaw, lanes>(c, q, out);                                                   \
  }                                                                                                \
  attribute double Cunningham##suffix(const RateColumns& c, const double* q,                       \
                                      const RateLawPass& out) {                                    \
    return Dispatch<Cunningham, lanes>(c, q, out);                                                 \
  }                                                                                                \
  attribute double Warren##suffix(const RateColumns& c, const double* q, const RateLawPass& out) { \
    return Dispatch<Warren, lanes>(c, q, out);                                                     \
  }                                                                                                \
  constexpr RateLawKernels k##suffix{SimdTarget::k##suffix, PowerLaw##suffix, Cunningham##suffix,  \
                                     Warren##suffix};

DRILLKIT_RATE_LAW_KERNELS(Baseline, , 2)
#if defined(__x86_64__)
DRILLKIT_RATE_LAW_KERNELS(Avx2, [[gnu::target("avx2,fma")]], 4)
DRILLKIT_RATE_LAW_KERNELS(Avx512, [[gnu::target("avx512f")]], 8)
#endif
#undef DRILLKIT_RATE_LAW_KERNELS

}  // namespace

RateLawSums RateLawKernels::For(RateLaw law) const {
  switch (law) {
    case RateLaw::kPowerLaw:
      return power_law;
    case RateLaw::kCunningham:
      return cunningham;
    case RateLaw::kWarren:
      break;
  }
  return warren;
}

const RateLawKernels& RateLawKernelsFor(SimdTarget target) {
  return SelectKernels(target, kBaseline, DRILLKIT_X86(&kAvx2), DRILLKIT_X86(&kAvx512));
}

const RateLawKernels& ActiveRateLawKernels() {
  static const RateLawKernels& kernels = RateLawKernelsFor(ActiveSimdTarget());
  return kernels;
}

}  // namespace drillkit::regression
