#include "identification/delayed_lag.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace drillkit::identification {
namespace {

// x' = A x + B u with the derivatives of A and B by each of the K physical parameters.
template <int N, int K>
struct Continuous {
  Eigen::Matrix<double, N, N> a;
  Eigen::Matrix<double, N, 1> b;
  std::array<Eigen::Matrix<double, N, N>, K> da;
  std::array<Eigen::Matrix<double, N, 1>, K> db;
};

Continuous<2, 2> SecondOrder(double wn, double zeta) {
  Continuous<2, 2> c;
  c.a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  c.b << 0.0, wn * wn;
  c.da[0] << 0.0, 0.0, -2.0 * wn, -2.0 * zeta;  // d/d wn
  c.db[0] << 0.0, 2.0 * wn;
  c.da[1] << 0.0, 0.0, 0.0, -2.0 * wn;  // d/d zeta
  c.db[1] << 0.0, 0.0;
  return c;
}

Continuous<1, 1> FirstOrder(double tau) {
  Continuous<1, 1> c;
  c.a << -1.0 / tau;
  c.b << 1.0 / tau;
  c.da[0] << 1.0 / (tau * tau);  // d/d tau
  c.db[0] << -1.0 / (tau * tau);
  return c;
}

// e^(A t) and Psi(t) = int_0^t e^(A s) ds B, and their derivatives by the parameters: the
// top block row of exp(t [M dM_1 .. dM_K; 0 M 0; ..; 0 .. M]) with M = [A B; 0 0] (Van Loan).
template <int N, int K>
struct Exponential {
  Eigen::Matrix<double, N, N> e;
  Eigen::Matrix<double, N, 1> psi;
  std::array<Eigen::Matrix<double, N, N>, K> de;
  std::array<Eigen::Matrix<double, N, 1>, K> dpsi;
};

template <int N, int K>
Exponential<N, K> Exp(const Continuous<N, K>& c, double t, bool derivatives) {
  constexpr int kM = N + 1;
  Exponential<N, K> out;
  const auto block = [&](Eigen::Ref<Eigen::MatrixXd> m, const Eigen::Matrix<double, N, N>& a,
                         const Eigen::Matrix<double, N, 1>& b) {
    m.topLeftCorner(N, N) = a * t;
    m.topRightCorner(N, 1) = b * t;
  };
  if (!derivatives) {
    Eigen::Matrix<double, kM, kM> m = Eigen::Matrix<double, kM, kM>::Zero();
    block(m, c.a, c.b);
    const Eigen::Matrix<double, kM, kM> x = m.exp();
    out.e = x.template topLeftCorner<N, N>();
    out.psi = x.template topRightCorner<N, 1>();
    return out;
  }
  constexpr int kBig = kM * (K + 1);
  Eigen::Matrix<double, kBig, kBig> m = Eigen::Matrix<double, kBig, kBig>::Zero();
  for (int j = 0; j <= K; ++j) block(m.template block<kM, kM>(j * kM, j * kM), c.a, c.b);
  for (int j = 0; j < K; ++j) {
    block(m.template block<kM, kM>(0, (j + 1) * kM), c.da[static_cast<std::size_t>(j)],
          c.db[static_cast<std::size_t>(j)]);
  }
  const Eigen::Matrix<double, kBig, kBig> x = m.exp();
  out.e = x.template topLeftCorner<N, N>();
  out.psi = x.template block<N, 1>(0, N);
  for (int j = 0; j < K; ++j) {
    const auto k = static_cast<std::size_t>(j);
    out.de[k] = x.template block<N, N>(0, (j + 1) * kM);
    out.dpsi[k] = x.template block<N, 1>(0, (j + 1) * kM + N);
  }
  return out;
}

template <int N, int K>
Continuous<N, K> Model(const Eigen::VectorXd& q) {
  if constexpr (N == 2) {
    return SecondOrder(q(0), q(1));
  } else {
    return FirstOrder(q(0));
  }
}

}  // namespace

int LagParameters(Lag lag) {
  return lag == Lag::kSecondOrder ? 3 : 2;
}

DelayedLag::DelayedLag(Lag lag, const Eigen::VectorXd& q, double rate_hz)
    : lag_(lag), q_(q), step_s_(1.0 / rate_hz) {}

void DelayedLag::Respond(const std::vector<double>& v, Eigen::Ref<Eigen::VectorXd> y) const {
  if (lag_ == Lag::kSecondOrder) {
    Run<2, 2>(v, y, nullptr);
  } else {
    Run<1, 1>(v, y, nullptr);
  }
}

void DelayedLag::Respond(const std::vector<double>& v,
                         Eigen::Ref<Eigen::VectorXd> y,
                         Eigen::Ref<Eigen::MatrixXd> sensitivity) const {
  if (lag_ == Lag::kSecondOrder) {
    Run<2, 2>(v, y, &sensitivity);
  } else {
    Run<1, 1>(v, y, &sensitivity);
  }
}

template <int N, int K>
void DelayedLag::Run(const std::vector<double>& v,
                     Eigen::Ref<Eigen::VectorXd> y,
                     Eigen::Ref<Eigen::MatrixXd>* sensitivity) const {
  using State = Eigen::Matrix<double, N, 1>;
  const double h = step_s_;
  const double delay_s = std::max(0.0, q_(K));
  const auto m = static_cast<long>(std::floor(delay_s / h));
  const double f = std::clamp(delay_s - static_cast<double>(m) * h, 0.0, h);
  const Continuous<N, K> c = Model<N, K>(q_);
  const bool derivatives = sensitivity != nullptr;
  const Exponential<N, K> whole = Exp(c, h, derivatives);
  const Exponential<N, K> rest = Exp(c, h - f, derivatives);
  const Eigen::Matrix<double, N, N>& phi = whole.e;
  const State gamma0 = rest.psi;
  const State gamma1 = whole.psi - rest.psi;
  const auto n = static_cast<long>(v.size());
  const auto input = [&](long j) { return v[static_cast<std::size_t>(std::max(j, 0L))]; };
  State x = State::Zero();
  if (!derivatives) {
    for (long k = 0; k < n; ++k) {
      y(k) = x(0);
      x = phi * x + gamma0 * input(k - m) + gamma1 * input(k - m - 1);
    }
    return;
  }
  std::array<State, K> s;
  std::array<State, K> dgamma0, dgamma1;
  for (std::size_t j = 0; j < K; ++j) {
    s[j].setZero();
    dgamma0[j] = rest.dpsi[j];
    dgamma1[j] = whole.dpsi[j] - rest.dpsi[j];
  }
  const State held = rest.e * c.b;  // dGamma0/df = -e^(A (h - f)) B, dGamma1/df = +that
  State s_delay = State::Zero();
  for (long k = 0; k < n; ++k) {
    y(k) = x(0);
    for (std::size_t j = 0; j < K; ++j) (*sensitivity)(k, static_cast<long>(j)) = s[j](0);
    (*sensitivity)(k, K) = s_delay(0);
    const double now = input(k - m), before = input(k - m - 1);
    for (std::size_t j = 0; j < K; ++j) {
      s[j] = phi * s[j] + whole.de[j] * x + dgamma0[j] * now + dgamma1[j] * before;
    }
    s_delay = phi * s_delay + held * (before - now);
    x = phi * x + gamma0 * now + gamma1 * before;
  }
}

}  // namespace drillkit::identification
