#include "filters/decimator.h"

#include <Eigen/Dense>
#include <string>

#include "core/error.h"
#include "filters/dot.h"
#include "filters/response.h"

namespace drillkit::filters {
namespace {

std::vector<double> RowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> out(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      out[static_cast<std::size_t>(r * m.cols() + c)] = m(r, c);
  }
  return out;
}

}  // namespace

Decimator::Decimator(int factor, SosCoefficients anti_alias, double sample_rate_hz)
    : factor_(factor), states_(2 * anti_alias.size()) {
  if (factor < 1) throw Error("the decimation factor must be at least 1");
  const double new_nyquist_hz = 0.5 * sample_rate_hz / factor;
  const double corner_hz = Summarize(anti_alias, sample_rate_hz).minus3db_hz;
  if (factor > 1 && corner_hz >= new_nyquist_hz) {
    throw Error("decimating by " + std::to_string(factor) +
                " leaves the anti-alias filter (-3 dB at " + std::to_string(corner_hz) +
                " Hz) above the new Nyquist frequency " + std::to_string(new_nyquist_hz) + " Hz");
  }
  // The cascade's state space in SosFilter's DF2T states [z1_0, z2_0, z1_1, ...]: each
  // section's input u (a row over the states and a coefficient on x) gives
  // y = b0 u + z1, z1' = b1 u - a1 y + z2, z2' = b2 u - a2 y, and y feeds the next.
  const auto n = static_cast<Eigen::Index>(states_);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  Eigen::RowVectorXd u_state = Eigen::RowVectorXd::Zero(n);
  double u_input = 1.0;
  for (std::size_t i = 0; i < anti_alias.size(); ++i) {
    const Biquad& q = anti_alias[i];
    const auto z1 = static_cast<Eigen::Index>(2 * i), z2 = z1 + 1;
    Eigen::RowVectorXd y_state = q.b0 * u_state;
    y_state(z1) += 1.0;
    const double y_input = q.b0 * u_input;
    a.row(z1) = q.b1 * u_state - q.a1 * y_state;
    a(z1, z2) += 1.0;
    b(z1) = q.b1 * u_input - q.a1 * y_input;
    a.row(z2) = q.b2 * u_state - q.a2 * y_state;
    b(z2) = q.b2 * u_input - q.a2 * y_input;
    u_state = y_state;
    u_input = y_input;
  }
  const auto m = static_cast<Eigen::Index>(factor);
  std::vector<Eigen::MatrixXd> power(static_cast<std::size_t>(m) + 1);  // A^k
  power[0] = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 1; k <= m; ++k)
    power[static_cast<std::size_t>(k)] = a * power[static_cast<std::size_t>(k - 1)];
  Eigen::MatrixXd weights(n + 1, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    weights(0, j) =
        j + 1 < m ? (u_state * power[static_cast<std::size_t>(m - 2 - j)] * b)(0) : u_input;
    weights.col(j).tail(n) = power[static_cast<std::size_t>(m - 1 - j)] * b;
  }
  step_a_ = RowMajor(a);
  step_b_.assign(b.data(), b.data() + n);
  advance_ = RowMajor(power[static_cast<std::size_t>(m)]);
  input_weights_ = RowMajor(weights);
  const Eigen::RowVectorXd out_state = u_state * power[static_cast<std::size_t>(m - 1)];
  out_state_.assign(out_state.data(), out_state.data() + n);
  state_.assign(states_, 0.0);
  next_state_.assign(states_, 0.0);
  pending_.reserve(static_cast<std::size_t>(factor));
}

void Decimator::Reset() {
  std::fill(state_.begin(), state_.end(), 0.0);
  pending_.clear();
}

void Decimator::SetSteadyState(double level) {
  // The fixed point s = A s + B level.
  const auto n = static_cast<Eigen::Index>(states_);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> a(
      step_a_.data(), n, n);
  const Eigen::Map<const Eigen::VectorXd> b(step_b_.data(), n);
  const Eigen::VectorXd s = (Eigen::MatrixXd::Identity(n, n) - a).partialPivLu().solve(b * level);
  state_.assign(s.data(), s.data() + n);
}

namespace {

// Blocks of M inputs through the block state-space form with N states, both known at
// compile time (the thesis's filters and factors), so that the loops unroll: the inputs'
// n + 1 dot products run in two interleaved partial sums each, which keeps the adder busy.
template <std::size_t M, std::size_t N>
void AdvanceFixed(const double* x,
                  std::size_t blocks,
                  const double* weights,
                  const double* out_state,
                  const double* advance,
                  double* state,
                  std::vector<double>& out) {
  double s[N];
  std::copy(state, state + N, s);
  for (std::size_t k = 0; k < blocks; ++k, x += M) {
    double even[N + 1] = {}, odd[N + 1] = {};
    for (std::size_t j = 0; j + 1 < M; j += 2) {
      for (std::size_t r = 0; r <= N; ++r) {
        even[r] += weights[r * M + j] * x[j];
        odd[r] += weights[r * M + j + 1] * x[j + 1];
      }
    }
    if constexpr (M % 2 == 1) {
      for (std::size_t r = 0; r <= N; ++r) even[r] += weights[r * M + M - 1] * x[M - 1];
    }
    double y = even[0] + odd[0];
    for (std::size_t c = 0; c < N; ++c) y += out_state[c] * s[c];
    out.push_back(y);
    double next[N];
    for (std::size_t r = 0; r < N; ++r) {
      next[r] = even[r + 1] + odd[r + 1];
      for (std::size_t c = 0; c < N; ++c) next[r] += advance[r * N + c] * s[c];
    }
    std::copy(next, next + N, s);
  }
  std::copy(s, s + N, state);
}

// Any factor and order.
void AdvanceAny(const double* x,
                std::size_t blocks,
                std::size_t m,
                std::size_t n,
                const double* weights,
                const double* out_state,
                const double* advance,
                double* state,
                double* next,
                std::vector<double>& out) {
  for (std::size_t k = 0; k < blocks; ++k, x += m) {
    out.push_back(Dot(weights, x, m) + Dot(out_state, state, n));
    for (std::size_t r = 0; r < n; ++r)
      next[r] = Dot(weights + (r + 1) * m, x, m) + Dot(advance + r * n, state, n);
    std::copy(next, next + n, state);
  }
}

}  // namespace

void Decimator::Advance(const double* x, std::size_t blocks, std::vector<double>& out) {
  out.reserve(out.size() + blocks);
  const double* w = input_weights_.data();
  const double* c = out_state_.data();
  const double* a = advance_.data();
  double* s = state_.data();
  // The thesis's chains: the 2-pole anti-alias filter from 100 Hz or 1 kHz to 10 Hz (5.1),
  // the 4th-order 50 Hz filter from 1 kHz to 200 Hz (6.2).
  if (states_ == 2 && factor_ == 10) return AdvanceFixed<10, 2>(x, blocks, w, c, a, s, out);
  if (states_ == 2 && factor_ == 100) return AdvanceFixed<100, 2>(x, blocks, w, c, a, s, out);
  if (states_ == 4 && factor_ == 5) return AdvanceFixed<5, 4>(x, blocks, w, c, a, s, out);
  AdvanceAny(x, blocks, static_cast<std::size_t>(factor_), states_, w, c, a, s, next_state_.data(),
             out);
}

void Decimator::ProcessBlock(std::span<const double> in, std::vector<double>& out) {
  const std::size_t m = static_cast<std::size_t>(factor_);
  std::size_t at = 0;
  if (!pending_.empty()) {
    const std::size_t take = std::min(m - pending_.size(), in.size());
    pending_.insert(pending_.end(), in.begin(), in.begin() + static_cast<long>(take));
    at = take;
    if (pending_.size() < m) return;
    Advance(pending_.data(), 1, out);
    pending_.clear();
  }
  const std::size_t blocks = (in.size() - at) / m;
  if (blocks > 0) Advance(in.data() + at, blocks, out);
  at += blocks * m;
  pending_.insert(pending_.end(), in.begin() + static_cast<long>(at), in.end());
}

}  // namespace drillkit::filters
