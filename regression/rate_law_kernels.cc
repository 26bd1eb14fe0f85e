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

// Each law gives f in every lane; from kFirst the residuals' Jacobian dr/dq = -df/dq column
// by column, and at kSecond their second derivatives d2r/dq_i dq_j, j <= i, packed row by row.
struct PowerLaw {
  static constexpr int kP = 3;
  static void Prepare(const double* q, double* prepared) {
    for (int i = 0; i < kP; ++i) prepared[i] = q[i];
  }
  // d2r/dq_i dq_j = -f z_i z_j with z = (1, ln W, ln N): J_i z_j.
  template <std::size_t L, Order kOrder, bool kExact>
  [[gnu::always_inline]] static void Eval(const double* q,
                                          const Lanes<L>& x,
                                          Vector<L>& f,
                                          Vector<L>* jacobian,
                                          Vector<L>* second,
                                          Mask<L>& outside) {
    f = q[0] + q[1] * x.ln_w + q[2] * x.ln_n;
    Exp<L, kExact>(f, outside);
    if constexpr (kOrder >= kFirst) {
      jacobian[0] = -f;
      jacobian[1] = -f * x.ln_w;
      jacobian[2] = -f * x.ln_n;
    }
    if constexpr (kOrder == kSecond) {
      second[0] = jacobian[0];
      second[1] = jacobian[1];
      second[2] = jacobian[1] * x.ln_w;
      second[3] = jacobian[2];
      second[4] = jacobian[2] * x.ln_w;
      second[5] = jacobian[2] * x.ln_n;
    }
  }
};

struct Cunningham {
  static constexpr int kP = 2;
  static void Prepare(const double* q, double* prepared) {
    for (int i = 0; i < kP; ++i) prepared[i] = q[i];
  }
  // d2r/dq_i dq_j = -f z_i z_j with z = (1, ln W).
  template <std::size_t L, Order kOrder, bool kExact>
  [[gnu::always_inline]] static void Eval(const double* q,
                                          const Lanes<L>& x,
                                          Vector<L>& f,
                                          Vector<L>* jacobian,
                                          Vector<L>* second,
                                          Mask<L>& outside) {
    f = q[0] + q[1] * x.ln_w + x.ln_n;
    Exp<L, kExact>(f, outside);
    if constexpr (kOrder >= kFirst) {
      jacobian[0] = -f;
      jacobian[1] = -f * x.ln_w;
    }
    if constexpr (kOrder == kSecond) {
      second[0] = jacobian[0];
      second[1] = jacobian[1];
      second[2] = jacobian[1] * x.ln_w;
    }
  }
};

struct Warren {
  static constexpr int kP = 3;
  // q with e^q0 and e^q2 after it, taken once a pass (libm's exp is not hoisted out of the
  // loop by the compiler).
  static void Prepare(const double* q, double* prepared) {
    for (int i = 0; i < kP; ++i) prepared[i] = q[i];
    prepared[3] = std::exp(q[0]);
    prepared[4] = std::exp(q[2]);
  }
  // f = 1 / D, D = A + C, A = e^q0 W^-2 N^-q1, C = e^q2 / N. With D_i = dD/dq_i
  // (A, -A ln N, C): dr/dq_i = f^2 D_i and d2r/dq_i dq_j = f^2 (D_ij - 2 f D_i D_j), where
  // D_00 = A, D_10 = -A ln N, D_11 = A ln^2 N, D_22 = C and D_20 = D_21 = 0.
  template <std::size_t L, Order kOrder, bool kExact>
  [[gnu::always_inline]] static void Eval(const double* q,
                                          const Lanes<L>& x,
                                          Vector<L>& f,
                                          Vector<L>* jacobian,
                                          Vector<L>* second,
                                          Mask<L>& outside) {
    const double e0 = q[3], e2 = q[4];
    Vector<L> a = -q[1] * x.ln_n;
    Exp<L, kExact>(a, outside);
    a *= e0 * x.inverse_w2;
    const Vector<L> c = e2 * x.inverse_n;
    f = 1.0 / (a + c);
    if constexpr (kOrder >= kFirst) {
      const Vector<L> f2 = f * f;
      const Vector<L> a_ln_n = a * x.ln_n;
      jacobian[0] = a * f2;
      jacobian[1] = -a_ln_n * f2;
      jacobian[2] = c * f2;
      if constexpr (kOrder == kSecond) {
        const Vector<L> twice_f = f + f;
        const Vector<L> d[3] = {a, -a_ln_n, c};
        second[0] = f2 * (a - twice_f * d[0] * d[0]);
        second[1] = f2 * (-a_ln_n - twice_f * d[1] * d[0]);
        second[2] = f2 * (a_ln_n * x.ln_n - twice_f * d[1] * d[1]);
        second[3] = f2 * (-twice_f * d[2] * d[0]);
        second[4] = f2 * (-twice_f * d[2] * d[1]);
        second[5] = f2 * (c - twice_f * d[2] * d[2]);
      }
    }
  }
};

// The running sums of a pass, lane by lane.
template <std::size_t L, int P>
struct Sums {
  Vector<L> cost{}, gradient[P]{}, gram[P * (P + 1) / 2]{}, hessian[P * (P + 1) / 2]{};
  Mask<L> outside{};
};

// Adds L observations (those of a lane with weight 0 add nothing).
template <typename Law, std::size_t L, Order kOrder, bool kExact>
[[gnu::always_inline]] inline void Add(const double* q,
                                       const Lanes<L>& x,
                                       const Vector<L>& weight,
                                       Sums<L, Law::kP>& s) {
  constexpr int kPacked = Law::kP * (Law::kP + 1) / 2;
  Vector<L> f, jacobian[Law::kP], second[kPacked];
  Law::template Eval<L, kOrder, kExact>(q, x, f, jacobian, second, s.outside);
  const Vector<L> r = (x.r - f) * weight;
  s.cost += r * r;
  if constexpr (kOrder >= kFirst) {
    int k = 0;
    for (int i = 0; i < Law::kP; ++i) {
      jacobian[i] *= weight;
      s.gradient[i] += jacobian[i] * r;
      for (int j = 0; j <= i; ++j, ++k) {
        const Vector<L> product = jacobian[i] * jacobian[j];
        s.gram[k] += product;
        if constexpr (kOrder == kSecond) s.hessian[k] += product + r * second[k];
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
    Load<L>(x.inverse_n, c.inverse_n + k);
    Load<L>(x.inverse_w2, c.inverse_w2 + k);
    Add<Law, L, kOrder, kExact>(q, x, one, s);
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
      x.inverse_n[i] = c.inverse_n[k + i];
      x.inverse_w2[i] = c.inverse_w2[k + i];
      weight[i] = 1.0;
    }
    Add<Law, L, kOrder, kExact>(q, x, weight, s);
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
