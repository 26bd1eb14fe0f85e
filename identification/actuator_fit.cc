#include "identification/actuator_fit.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "fitting/levenberg_marquardt.h"
#include "identification/delayed_lag.h"

namespace drillkit::identification {
namespace {

// The other variable counts as steady over a step's window within these.
constexpr double kSteadyFeedPsi = 100.0;
constexpr double kSteadyRpm = 5.0;

// One step's window: the (filtered) input and response, their pre-step levels.
struct Window {
  std::vector<double> u, y;
  double u0 = 0.0, y0 = 0.0;
  double rate_hz = 200.0;
  std::vector<double> v;      // u - u0, the lag's input
  Eigen::VectorXd deviation;  // y - y0, its response
};

double Mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t k = from; k < to; ++k) sum += v[k];
  return sum / static_cast<double>(std::max<std::size_t>(1, to - from));
}

// The windows' residuals (y - y0) - gain x1 stacked, x1 the lag's response to u - u0, at
// q = (the lag's parameters, gain); with the Jacobian when asked (the lag's sensitivities
// times -gain, and -x1 for the gain).
class StepResiduals {
 public:
  StepResiduals(Lag lag, const std::vector<Window>& windows) : lag_(lag), windows_(windows) {
    for (const Window& w : windows) rows_ += static_cast<Eigen::Index>(w.y.size());
  }

  void operator()(const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* jacobian) const {
    const int p = LagParameters(lag_);
    const double gain = q(p);
    r.resize(rows_);
    if (jacobian != nullptr) jacobian->resize(rows_, p + 1);
    Eigen::Index at = 0;
    for (const Window& w : windows_) {
      const auto n = static_cast<Eigen::Index>(w.y.size());
      const DelayedLag response(lag_, q.head(p), w.rate_hz);
      auto x1 = r.segment(at, n);
      if (jacobian != nullptr) {
        response.Respond(w.v, x1, jacobian->block(at, 0, n, p));
        jacobian->block(at, 0, n, p) *= -gain;
        jacobian->col(p).segment(at, n) = -x1;
      } else {
        response.Respond(w.v, x1);
      }
      x1 = w.deviation - gain * x1;
      at += n;
    }
  }

  // The cost at the lag's parameters `lag_q` but the delay, for each delay of `delays`
  // (whole samples), with the gain that minimises it (closed form: the response is linear in
  // the gain), and that gain. Every delay from two runs of the undelayed lag per window, by
  // linearity: the delayed input is v[0] throughout plus v - v[0] shifted by m samples, so
  // x1_m[k] = v[0] S[k] + Z[k - m], S the response to 1 and Z to v - v[0] (0 before k = 1).
  std::vector<double> ProfiledCosts(Eigen::VectorXd lag_q,
                                    const std::vector<Eigen::Index>& delays,
                                    std::vector<double>& gains) const {
    const int p = LagParameters(lag_);
    lag_q(p - 1) = 0.0;
    std::vector<double> yy(delays.size()), yx(delays.size()), xx(delays.size());
    for (const Window& w : windows_) {
      const auto n = static_cast<Eigen::Index>(w.y.size());
      const DelayedLag undelayed(lag_, lag_q, w.rate_hz);
      std::vector<double> moved(w.v.size());
      for (std::size_t k = 0; k < w.v.size(); ++k) moved[k] = w.v[k] - w.v[0];
      Eigen::VectorXd unit(n), shifted(n);
      undelayed.Respond(std::vector<double>(w.v.size(), 1.0), unit);
      undelayed.Respond(moved, shifted);
      const double v0 = w.v[0];
      const double yy_w = w.deviation.squaredNorm(), yu = w.deviation.dot(unit),
                   uu = unit.squaredNorm();
      for (std::size_t i = 0; i < delays.size(); ++i) {
        // x1 = v0 unit + (Z shifted by m): its products with y and itself, term by term.
        const Eigen::Index m = std::min(delays[i], n);
        const auto z = shifted.head(n - m);
        yy[i] += yy_w;
        yx[i] += v0 * yu + w.deviation.tail(n - m).dot(z);
        xx[i] += v0 * v0 * uu + 2.0 * v0 * unit.tail(n - m).dot(z) + z.squaredNorm();
      }
    }
    std::vector<double> costs(delays.size());
    gains.assign(delays.size(), 1.0);
    for (std::size_t i = 0; i < delays.size(); ++i) {
      if (xx[i] > 0.0) gains[i] = yx[i] / xx[i];
      costs[i] = xx[i] > 0.0 ? yy[i] - yx[i] * yx[i] / xx[i] : yy[i];
    }
    return costs;
  }

 private:
  Lag lag_;
  const std::vector<Window>& windows_;
  Eigen::Index rows_ = 0;
};

std::vector<Window> Windows(const std::vector<double>& u,
                            const std::vector<double>& y,
                            double rate_hz,
                            const std::vector<Step>& steps) {
  std::vector<Window> out;
  const std::size_t pre = static_cast<std::size_t>(0.25 * rate_hz);
  for (const Step& s : steps) {
    Window w;
    w.rate_hz = rate_hz;
    w.u.assign(u.begin() + static_cast<long>(s.start), u.begin() + static_cast<long>(s.end));
    w.y.assign(y.begin() + static_cast<long>(s.start), y.begin() + static_cast<long>(s.end));
    w.u0 = Mean(w.u, 0, pre);
    w.y0 = Mean(w.y, 0, pre);
    for (const double value : w.u) w.v.push_back(value - w.u0);
    w.deviation =
        Eigen::Map<const Eigen::VectorXd>(w.y.data(), static_cast<Eigen::Index>(w.y.size()))
            .array() -
        w.y0;
    out.push_back(std::move(w));
  }
  return out;
}

// Fits the windows jointly from `start` (the lag's parameters, then the gain) within the
// box; fills the statistics. Throws drillkit::NoResultError when the solution is unusable.
ActuatorFit Solve(Lag lag,
                  const std::vector<Window>& windows,
                  const Eigen::VectorXd& start,
                  const std::vector<std::string>& names,
                  const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper) {
  const StepResiduals residuals(lag, windows);
  const fitting::LeastSquaresSolution solution = fitting::SolveLeastSquares(
      [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* j) { residuals(q, r, j); },
      start, lower, upper);
  if (!solution.usable) throw NoResultError("the actuator fit did not converge");
  const Eigen::VectorXd& q = solution.q;
  const Eigen::VectorXd& r = solution.residuals;

  ActuatorFit fit;
  fit.steps = static_cast<int>(windows.size());
  // Residuals at the solution: fit %, lag-1 autocorrelation, the residual variance.
  double total = 0.0, lag1 = 0.0;
  Eigen::Index at = 0;
  for (const Window& w : windows) {
    StepResponse response;
    for (auto* column :
         {&response.time_s, &response.setpoint, &response.measured, &response.fitted})
      column->reserve(w.y.size());
    const double mean = Mean(w.y, 0, w.y.size());
    for (std::size_t k = 0; k < w.y.size(); ++k, ++at) {
      response.time_s.push_back(static_cast<double>(k) / w.rate_hz);
      response.setpoint.push_back(w.u[k]);
      response.measured.push_back(w.y[k]);
      response.fitted.push_back(w.y[k] - r(at));
      total += (w.y[k] - mean) * (w.y[k] - mean);
      if (k > 0) lag1 += r(at) * r(at - 1);
    }
    fit.responses.push_back(std::move(response));
  }
  const auto p = static_cast<int>(q.size());
  const double rss = r.squaredNorm();
  fit.samples = static_cast<int>(r.size());
  fit.fit_percent = 100.0 * (1.0 - std::sqrt(rss / total));
  fit.residual_lag1 = rss > 0.0 ? lag1 / rss : 0.0;
  const Eigen::VectorXd se = fitting::StandardErrors(solution, r.size());
  for (int i = 0; i < p; ++i) {
    fit.parameters.push_back(
        fitting::MakeEstimate(names[static_cast<std::size_t>(i)], q(i), se(i), fit.samples - p));
  }
  return fit;
}

// The delay's profile: over 0-1 s in 50 ms steps (each the nearest whole sample), the lag's
// other parameters held at `start`, the gain at its best for each delay, so that a bad first
// crossing cannot trap the fit. Returns `start` (the lag's parameters, then the gain) moved
// to the delay of least cost, if it costs less than `start` itself.
Eigen::VectorXd ProfileDelay(Lag lag, const std::vector<Window>& windows, Eigen::VectorXd start) {
  const StepResiduals residuals(lag, windows);
  const int p = LagParameters(lag);
  const double rate_hz = windows.front().rate_hz;
  std::vector<Eigen::Index> delays;
  for (int step = 0; step <= 20; ++step) delays.push_back(std::lround(0.05 * step * rate_hz));
  std::vector<double> gains;
  const std::vector<double> costs = residuals.ProfiledCosts(start.head(p), delays, gains);
  Eigen::VectorXd r;
  residuals(start, r, nullptr);
  double best = r.squaredNorm();
  for (std::size_t i = 0; i < delays.size(); ++i) {
    if (costs[i] < best) {
      best = costs[i];
      start(p - 1) = static_cast<double>(delays[i]) / rate_hz;
      start(p) = gains[i];
    }
  }
  return start;
}

// From the first window: gain, the first crossing (2 % of the final change) after the
// step, and the rise to the peak.
struct FirstLook {
  double gain = 1.0, crossing_s = 0.0, peak_s = 0.0, overshoot = 0.0, rise63_s = 0.0;
};

FirstLook Look(const Window& w, double step_offset_s) {
  FirstLook f;
  const std::size_t n = w.y.size();
  const std::size_t tail = static_cast<std::size_t>(0.5 * w.rate_hz);
  const double dy = Mean(w.y, n - std::min(n, tail), n) - w.y0;
  const double du = Mean(w.u, n - std::min(n, tail), n) - w.u0;
  f.gain = du != 0.0 ? dy / du : 1.0;
  double peak = 0.0;
  bool crossed = false, rose = false;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / w.rate_hz - step_offset_s;
    const double change = (w.y[k] - w.y0) / dy;
    if (!crossed && change > 0.02 && t > 0.0) crossed = true, f.crossing_s = t;
    if (!rose && change > 0.632 && t > 0.0) rose = true, f.rise63_s = t;
    if (change > peak) peak = change, f.peak_s = t;
  }
  f.overshoot = std::max(0.0, peak - 1.0);
  return f;
}

// First-order step responses each from its own start t0_i and size A_i, one tau:
// r = (W - W0) - A_i (1 - e^(-(t - t0_i) / tau)) after t0_i, W - W0 before, at
// q = (tau, t0_1, A_1, t0_2, A_2, ...), with the Jacobian.
void FreeResponses(const std::vector<Window>& windows,
                   const Eigen::VectorXd& q,
                   Eigen::VectorXd& r,
                   Eigen::MatrixXd* jacobian) {
  Eigen::Index rows = 0;
  for (const Window& w : windows) rows += static_cast<Eigen::Index>(w.y.size());
  r.resize(rows);
  if (jacobian != nullptr) jacobian->setZero(rows, q.size());
  const double tau = q(0);
  Eigen::Index at = 0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const Window& w = windows[i];
    const auto own = static_cast<Eigen::Index>(1 + 2 * i);
    const double t0 = q(own), size = q(own + 1);
    for (std::size_t k = 0; k < w.y.size(); ++k, ++at) {
      const double dt = static_cast<double>(k) / w.rate_hz - t0;
      const double fall = dt > 0.0 ? std::exp(-dt / tau) : 1.0;
      r(at) = w.deviation(static_cast<Eigen::Index>(k)) - size * (1.0 - fall);
      if (jacobian != nullptr && dt > 0.0) {  // before t0_i the row is 0
        (*jacobian)(at, 0) = size * fall * dt / (tau * tau);
        (*jacobian)(at, own) = size * fall / tau;
        (*jacobian)(at, own + 1) = -(1.0 - fall);
      }
    }
  }
}

// The steps of a test of one actuator: to and from a running level (a step from or to
// standstill crosses the friction's Coulomb term, no linear model's business), with the
// other variable steady over the window (within `other_range`).
std::vector<Step> TestSteps(std::vector<Step> steps,
                            const std::vector<double>& other,
                            double other_range,
                            double min_step) {
  std::erase_if(steps, [&](const Step& s) {
    if (std::abs(s.from) < min_step || std::abs(s.to) < min_step) return true;
    const auto [low, high] = std::minmax_element(other.begin() + static_cast<long>(s.start),
                                                 other.begin() + static_cast<long>(s.end));
    return *high - *low > other_range;
  });
  return steps;
}

}  // namespace

std::optional<Estimate> ActuatorFit::Find(const std::string& name) const {
  for (const Estimate& p : parameters) {
    if (p.name == name) return p;
  }
  return std::nullopt;
}

std::optional<RotaryEstimates> ActuatorFit::Rotary() const {
  const auto wn = Find("wn_rad_per_s"), zeta = Find("zeta"), delay = Find("delay_s"),
             gain = Find("gain");
  if (!wn || !zeta || !delay || !gain) return std::nullopt;
  return RotaryEstimates{*wn, *zeta, *delay, *gain};
}

std::optional<FeedEstimates> ActuatorFit::Feed() const {
  const auto tau = Find("tau_s"), delay = Find("delay_s"), gain = Find("gain");
  if (!tau || !delay || !gain) return std::nullopt;
  return FeedEstimates{*tau, *delay, *gain};
}

ActuatorFit FitRotaryActuator(const DynamicsSeries& series, const StepSettings& settings) {
  if (series.rpm_setpoint.empty()) {
    throw NoResultError(
        "the rotary actuator needs the rotary speed set-point, which the map lacks");
  }
  const std::vector<Step> steps =
      TestSteps(FindSteps(series.rpm_setpoint, series.rate_hz, settings), series.feed_psi,
                kSteadyFeedPsi, settings.min_step);
  if (steps.empty()) {
    throw NoResultError(
        "no step of the rotary speed set-point between running speeds with the "
        "feed steady in the log");
  }
  const std::vector<Window> windows =
      Windows(series.rpm_setpoint, series.rpm, series.rate_hz, steps);
  // A first look at the first step: overshoot gives zeta, the peak time wn, the first
  // crossing the delay (the thesis's way, section 6.2).
  const double offset_s = static_cast<double>(steps[0].at - steps[0].start) / series.rate_hz;
  const FirstLook f = Look(windows[0], offset_s);
  const double lnm = std::log(std::max(f.overshoot, 1e-3));
  const double zeta =
      f.overshoot > 0.005 ? -lnm / std::sqrt(std::numbers::pi * std::numbers::pi + lnm * lnm) : 0.9;
  const double peak = std::max(f.peak_s - f.crossing_s, 0.05);
  const double wn = f.overshoot > 0.005 ? std::numbers::pi / (peak * std::sqrt(1.0 - zeta * zeta))
                                        : 2.0 / std::max(f.rise63_s - f.crossing_s, 0.05);
  const Eigen::VectorXd start =
      ProfileDelay(Lag::kSecondOrder, windows, Eigen::Vector4d(wn, zeta, f.crossing_s, f.gain));
  ActuatorFit fit =
      Solve(Lag::kSecondOrder, windows, start, {"wn_rad_per_s", "zeta", "delay_s", "gain"},
            Eigen::Vector4d(0.05, 0.01, 0.0, 0.01), Eigen::Vector4d(200.0, 5.0, 2.0, 100.0));
  fit.model = "second order plus delay (eq 6.2)";
  fit.notes.push_back(series.filters +
                      ", on the set-point and the response alike: the filter's "
                      "delay cancels");
  return fit;
}

ActuatorFit FitFeedActuator(const DynamicsSeries& series,
                            double assumed_delay_s,
                            const StepSettings& settings) {
  const bool have_setpoint = !series.feed_setpoint_psi.empty();
  const std::vector<double>& level = have_setpoint ? series.feed_setpoint_psi : series.feed_psi;
  const std::vector<Step> steps = TestSteps(FindSteps(level, series.rate_hz, settings), series.rpm,
                                            kSteadyRpm, settings.min_step);
  if (steps.empty()) {
    throw NoResultError("no step of the feed pressure with the rotary speed steady in the log");
  }
  if (have_setpoint) {
    const std::vector<Window> windows =
        Windows(series.feed_setpoint_psi, series.feed_psi, series.rate_hz, steps);
    const double offset_s = static_cast<double>(steps[0].at - steps[0].start) / series.rate_hz;
    const FirstLook f = Look(windows[0], offset_s);
    const Eigen::VectorXd start = ProfileDelay(
        Lag::kFirstOrder, windows,
        Eigen::Vector3d(std::max(f.rise63_s - f.crossing_s, 0.02), f.crossing_s, f.gain));
    ActuatorFit fit = Solve(Lag::kFirstOrder, windows, start, {"tau_s", "delay_s", "gain"},
                            Eigen::Vector3d(0.005, 0.0, 0.01), Eigen::Vector3d(60.0, 2.0, 100.0));
    fit.model = "first order plus delay (eq 6.4)";
    fit.notes.push_back(series.filters +
                        ", on the set-point and the response alike: the "
                        "filter's delay cancels");
    return fit;
  }
  // No set-point: each response W0 + A (1 - e^(-(t - t0)/tau)) from its own t0 and A, one
  // tau for all; the delay cannot be told from the unrecorded step time.
  const std::vector<Window> windows =
      Windows(series.feed_psi, series.feed_psi, series.rate_hz, steps);
  Eigen::VectorXd start(static_cast<Eigen::Index>(1 + 2 * windows.size()));
  start(0) = 0.2;
  double total = 0.0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const Window& w = windows[i];
    const auto own = static_cast<Eigen::Index>(1 + 2 * i);
    start(own) = static_cast<double>(steps[i].at - steps[i].start) / series.rate_hz;
    start(own + 1) = w.y.back() - w.y0;
    const double mean = Mean(w.y, 0, w.y.size());
    for (const double y : w.y) total += (y - mean) * (y - mean);
  }
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(start.size(), -INFINITY);
  lower(0) = 0.005;
  const fitting::LeastSquaresSolution solution =
      fitting::SolveLeastSquares([&](const Eigen::VectorXd& q, Eigen::VectorXd& r,
                                     Eigen::MatrixXd* j) { FreeResponses(windows, q, r, j); },
                                 start, lower, Eigen::VectorXd::Constant(start.size(), INFINITY));
  if (!solution.usable) throw NoResultError("the actuator fit did not converge");
  ActuatorFit fit;
  fit.model = "first order plus delay (eq 6.4), time constant from the responses alone";
  fit.steps = static_cast<int>(windows.size());
  int samples = 0;
  for (const Window& w : windows) samples += static_cast<int>(w.y.size());
  fit.samples = samples;
  const double rss = solution.rss;
  fit.fit_percent = 100.0 * (1.0 - std::sqrt(rss / total));
  const auto dof = samples - static_cast<int>(solution.q.size());
  fit.parameters = {fitting::MakeEstimate("tau_s", solution.q(0),
                                          fitting::StandardErrors(solution, samples)(0), dof),
                    fitting::MakeEstimate("delay_s", assumed_delay_s, 0.0, dof),
                    fitting::MakeEstimate("gain", 1.0, 0.0, dof)};
  fit.delay_assumed = true;
  fit.residual_lag1 = std::nan("");
  std::ostringstream assumed;
  assumed << assumed_delay_s;
  fit.notes.push_back("no feed set-point recorded: the delay is assumed, " + assumed.str() +
                      " s, and the gain 1");
  fit.notes.push_back(series.filters + ", on the response");
  return fit;
}

}  // namespace drillkit::identification
