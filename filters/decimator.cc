#include "filters/decimator.h"

#include <Eigen/Dense>
#include <string>

#include "core/error.h"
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

Decimator::Decimator(int factor,
                     SosCoefficients anti_alias,
                     double sample_rate_hz,
                     const FilterKernels& kernels)
    : factor_(factor), states_(2 * anti_alias.size()), kernels_(&kernels) {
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
  // Rows: the output, then the states; columns: the inputs, then the states before.
  Eigen::MatrixXd form(n + 1, m + n);
  for (Eigen::Index j = 0; j < m; ++j) {
    form(0, j) =
        j + 1 < m ? (u_state * power[static_cast<std::size_t>(m - 2 - j)] * b)(0) : u_input;
    form.col(j).tail(n) = power[static_cast<std::size_t>(m - 1 - j)] * b;
  }
  form.block(0, m, 1, n) = u_state * power[static_cast<std::size_t>(m - 1)];
  form.block(1, m, n, n) = power[static_cast<std::size_t>(m)];
  const std::size_t stride = (states_ + 1 + 7) / 8 * 8;
  columns_.assign(stride * static_cast<std::size_t>(m + n), 0.0);
  for (Eigen::Index c = 0; c < form.cols(); ++c) {
    for (Eigen::Index r = 0; r <= n; ++r)
      columns_[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(r)] = form(r, c);
  }
  stride_ = stride;
  step_a_ = RowMajor(a);
  step_b_.assign(b.data(), b.data() + n);
  state_.assign(states_, 0.0);
  scratch_.assign(stride, 0.0);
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

void Decimator::Advance(const double* x, std::size_t blocks, std::vector<double>& out) {
  const std::size_t at = out.size();
  out.resize(at + blocks);
  const BlockForm form{static_cast<std::size_t>(factor_), states_, stride_, columns_.data()};
  kernels_->advance_blocks(form, x, blocks, state_.data(), scratch_.data(), out.data() + at);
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
