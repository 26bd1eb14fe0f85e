#include "identification/actuator_fit.h"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "fitting/quiet_ceres.h"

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
};

double Mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t k = from; k < to; ++k) sum += v[k];
  return sum / static_cast<double>(std::max<std::size_t>(1, to - from));
}

// The response of a second-order (eq 6.2) or first-order (eq 6.4) actuator with delay to
// the window's input deviation, by RK4 at the series' step, the delayed input interpolated.
template <bool kSecondOrder>
struct ResponseCost {
  const Window* w;
  ceres::Grid1D<double> grid;
  ceres::CubicInterpolator<ceres::Grid1D<double>> input;

  explicit ResponseCost(const Window* window)
      : w(window), grid(window->u.data(), 0, static_cast<int>(window->u.size())), input(grid) {}

  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    const T* q = p[0];
    const double h = 1.0 / w->rate_hz;
    // Parameters: wn, zeta, delay, gain (second order); tau, delay, gain (first order).
    const T delay_samples = (kSecondOrder ? q[2] : q[1]) * T(w->rate_hz);
    const T gain = kSecondOrder ? q[3] : q[2];
    const auto v = [&](double at) {
      T value;
      input.Evaluate(T(at) - delay_samples, &value);
      return gain * (value - T(w->u0));
    };
    const auto derivative = [&](const T& x1, const T& x2, const T& drive, T& d1, T& d2) {
      if constexpr (kSecondOrder) {
        d1 = x2;
        d2 = q[0] * q[0] * (drive - x1) - T(2.0) * q[1] * q[0] * x2;
      } else {
        d1 = (drive - x1) / q[0];
        d2 = T(0.0);
      }
    };
    T x1(0.0), x2(0.0);
    const std::size_t n = w->y.size();
    for (std::size_t k = 0; k < n; ++k) {
      residual[k] = T(w->y[k] - w->y0) - x1;
      if (k + 1 == n) break;
      const double at = static_cast<double>(k);
      const T v0 = v(at), vh = v(at + 0.5), v1 = v(at + 1.0);
      T a1, a2, b1, b2, c1, c2, d1, d2;
      derivative(x1, x2, v0, a1, a2);
      derivative(x1 + T(0.5 * h) * a1, x2 + T(0.5 * h) * a2, vh, b1, b2);
      derivative(x1 + T(0.5 * h) * b1, x2 + T(0.5 * h) * b2, vh, c1, c2);
      derivative(x1 + T(h) * c1, x2 + T(h) * c2, v1, d1, d2);
      x1 += T(h / 6.0) * (a1 + T(2.0) * b1 + T(2.0) * c1 + d1);
      x2 += T(h / 6.0) * (a2 + T(2.0) * b2 + T(2.0) * c2 + d2);
    }
    return true;
  }
};

// Up to 200 iterations, nothing printed; throws drillkit::NoResultError when the solution
// is unusable.
ceres::Solver::Summary SolveQuietly(ceres::Problem& problem) {
  ceres::Solver::Summary summary;
  ceres::Solve(fitting::QuietSolverOptions(), &problem, &summary);
  if (!summary.IsSolutionUsable()) throw NoResultError("the actuator fit did not converge");
  return summary;
}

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
    out.push_back(std::move(w));
  }
  return out;
}

// The window's residuals y - y_hat at `q`.
template <bool kSecondOrder, int P>
std::vector<double> Residuals(const Window& w, const std::array<double, P>& q) {
  std::vector<double> r(w.y.size());
  const double* blocks[] = {q.data()};
  const ResponseCost<kSecondOrder> cost(&w);
  cost(blocks, r.data());
  return r;
}

// Fits the windows jointly from `start`; fills the statistics.
template <bool kSecondOrder, int P>
ActuatorFit Solve(const std::vector<Window>& windows,
                  std::array<double, P> start,
                  const std::array<std::string, P>& names,
                  const std::array<double, P>& lower,
                  const std::array<double, P>& upper) {
  fitting::SilenceCeres();
  ceres::Problem problem;
  std::array<double, P> q = start;
  for (const Window& w : windows) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ResponseCost<kSecondOrder>, 4>(
        new ResponseCost<kSecondOrder>(&w));
    cost->AddParameterBlock(P);
    cost->SetNumResiduals(static_cast<int>(w.y.size()));
    problem.AddResidualBlock(cost, nullptr, q.data());
  }
  for (int i = 0; i < P; ++i) {
    problem.SetParameterLowerBound(q.data(), i, lower[static_cast<std::size_t>(i)]);
    problem.SetParameterUpperBound(q.data(), i, upper[static_cast<std::size_t>(i)]);
  }
  SolveQuietly(problem);

  ActuatorFit fit;
  fit.steps = static_cast<int>(windows.size());
  // Residuals at the solution: fit %, lag-1 autocorrelation, the residual variance.
  double rss = 0.0, total = 0.0, lag = 0.0, energy = 0.0;
  int samples = 0;
  for (const Window& w : windows) {
    const std::vector<double> r = Residuals<kSecondOrder, P>(w, q);
    StepResponse response;
    for (std::size_t k = 0; k < r.size(); ++k) {
      response.time_s.push_back(static_cast<double>(k) / w.rate_hz);
      response.setpoint.push_back(w.u[k]);
      response.measured.push_back(w.y[k]);
      response.fitted.push_back(w.y[k] - r[k]);
    }
    fit.responses.push_back(std::move(response));
    const double mean = Mean(w.y, 0, w.y.size());
    for (std::size_t k = 0; k < r.size(); ++k) {
      rss += r[k] * r[k];
      total += (w.y[k] - mean) * (w.y[k] - mean);
      if (k > 0) lag += r[k] * r[k - 1];
      energy += r[k] * r[k];
    }
    samples += static_cast<int>(r.size());
  }
  fit.samples = samples;
  fit.fit_percent = 100.0 * (1.0 - std::sqrt(rss / total));
  fit.residual_lag1 = energy > 0.0 ? lag / energy : 0.0;
  std::array<double, P * P> c{};
  ceres::Covariance covariance(fitting::DenseCovariance());
  const std::vector<std::pair<const double*, const double*>> block = {{q.data(), q.data()}};
  const bool have = covariance.Compute(block, &problem) &&
                    covariance.GetCovarianceBlock(q.data(), q.data(), c.data());
  const double variance = rss / std::max(1, samples - P);
  for (int i = 0; i < P; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    fit.parameters.push_back(fitting::MakeEstimate(
        names[k], q[k], have ? std::sqrt(std::max(0.0, variance * c[k * P + k])) : std::nan(""),
        samples - P));
  }
  return fit;
}

// The cost of the windows at `q` (for the delay sweep).
template <bool kSecondOrder, int P>
double Cost(const std::vector<Window>& windows, const std::array<double, P>& q) {
  double sum = 0.0;
  for (const Window& w : windows) {
    for (const double v : Residuals<kSecondOrder, P>(w, q)) sum += v * v;
  }
  return sum;
}

// A coarse delay sweep over 0-1 s in 50 ms steps, the other parameters held at `start`,
// so that a bad first crossing cannot trap the fit: `start` moves to the best delay.
template <bool kSecondOrder, int P>
void SweepDelay(const std::vector<Window>& windows,
                std::size_t delay,
                std::array<double, P>& start) {
  double best = Cost<kSecondOrder, P>(windows, start);
  for (double d = 0.0; d <= 1.0 + 1e-9; d += 0.05) {
    std::array<double, P> q = start;
    q[delay] = d;
    const double c = Cost<kSecondOrder, P>(windows, q);
    if (c < best) best = c, start = q;
  }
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

// A first-order step response from its own start t0 and size A: W - W0 at time t.
struct FreeResponse {
  double t, y;
  template <typename T>
  bool operator()(const T* const tau, const T* const own, T* r) const {
    const T dt = T(t) - own[0];
    const T rise = dt > T(0.0) ? own[1] * (T(1.0) - exp(-dt / tau[0])) : T(0.0);
    r[0] = T(y) - rise;
    return true;
  }
};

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
  std::array<double, 4> start = {wn, zeta, f.crossing_s, f.gain};
  SweepDelay<true, 4>(windows, 2, start);
  ActuatorFit fit = Solve<true, 4>(windows, start, {"wn_rad_per_s", "zeta", "delay_s", "gain"},
                                   {0.05, 0.01, 0.0, 0.01}, {200.0, 5.0, 2.0, 100.0});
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
    std::array<double, 3> start = {std::max(f.rise63_s - f.crossing_s, 0.02), f.crossing_s, f.gain};
    SweepDelay<false, 3>(windows, 1, start);
    ActuatorFit fit = Solve<false, 3>(windows, start, {"tau_s", "delay_s", "gain"},
                                      {0.005, 0.0, 0.01}, {60.0, 2.0, 100.0});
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
  fitting::SilenceCeres();
  ceres::Problem problem;
  double tau = 0.2;
  std::vector<std::array<double, 2>> own(windows.size());  // t0, A per step
  int samples = 0;
  double total = 0.0;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const Window& w = windows[i];
    const double offset_s = static_cast<double>(steps[i].at - steps[i].start) / series.rate_hz;
    own[i] = {offset_s, w.y.back() - w.y0};
    const double mean = Mean(w.y, 0, w.y.size());
    for (std::size_t k = 0; k < w.y.size(); ++k) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<FreeResponse, 1, 1, 2>(
              new FreeResponse{static_cast<double>(k) / w.rate_hz, w.y[k] - w.y0}),
          nullptr, &tau, own[i].data());
      total += (w.y[k] - mean) * (w.y[k] - mean);
      ++samples;
    }
  }
  problem.SetParameterLowerBound(&tau, 0, 0.005);
  const ceres::Solver::Summary summary = SolveQuietly(problem);
  ActuatorFit fit;
  fit.model = "first order plus delay (eq 6.4), time constant from the responses alone";
  fit.steps = static_cast<int>(windows.size());
  fit.samples = samples;
  const double rss = 2.0 * summary.final_cost;
  fit.fit_percent = 100.0 * (1.0 - std::sqrt(rss / total));
  ceres::Covariance covariance(fitting::DenseCovariance());
  double c = std::nan("");
  const std::vector<std::pair<const double*, const double*>> block = {{&tau, &tau}};
  if (covariance.Compute(block, &problem)) covariance.GetCovarianceBlock(&tau, &tau, &c);
  fit.parameters = {
      fitting::MakeEstimate(
          "tau_s", tau, std::sqrt(std::max(0.0, c * rss / std::max(1, samples - 1))), samples - 1),
      fitting::MakeEstimate("delay_s", assumed_delay_s, 0.0, samples - 1),
      fitting::MakeEstimate("gain", 1.0, 0.0, samples - 1)};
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
