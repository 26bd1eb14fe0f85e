// The fits of issue 6 against SciPy, side by side in one run (bench/peers/fit_peer.py, with
// Debian's python3-numpy and python3-scipy, on the same data made by the same formulas):
//  1. the power-law fit ln R = ln K + x ln W + y ln N over N observations: drillkit's QR with
//     standard errors against numpy.linalg.lstsq; and drillkit's whole rock fit (screens,
//     Huber rule, QR, the R-space fit and chapter 3's forms by Levenberg-Marquardt on their
//     analytic Jacobians, P_dist, Warren's torque model) against the same job in numpy and
//     scipy.optimize.least_squares;
//  2. one second-order-plus-delay fit of a 10 s step at 200 Hz: drillkit's (the exact
//     zero-order-hold response and its sensitivities, the delay's profile, then
//     Levenberg-Marquardt) against least_squares on the model's closed-form step response
//     (the peer's easiest case: it knows the input is a step);
//  3. `drillkit fit` on all of samples/logs/ (no SciPy counterpart: it reads FLAC).
// Usage: fit_bench [observations=1e5] [repeats=5]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "identification/actuator_fit.h"
#include "regression/least_squares.h"
#include "regression/rock_fits.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Observation i: the peer's formula, term for term.
void Observation(std::size_t i, double& w, double& n, double& r) {
  w = 500.0 + static_cast<double>(i * 7919 % 2000);
  n = 30.0 + static_cast<double>(i * 104729 % 90);
  r = 0.01 * std::pow(w, 0.8) * std::pow(n, 1.1) *
      std::exp(0.05 * std::sin(0.7 * static_cast<double>(i)));
}

// The 10 s step: set-point 40 -> 60 rev/min at 2 s (after a 2 s plateau), response of eq 6.2
// (wn 4.7, zeta 0.65, delay 0.2 s, gain 0.99) in closed form, plus a deterministic ripple.
drillkit::identification::DynamicsSeries Step() {
  drillkit::identification::DynamicsSeries s;
  const double wn = 4.7, zeta = 0.65, delay = 0.2, gain = 0.99;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (int k = 0; k < 2400; ++k) {
    const double t = k / 200.0;
    s.rpm_setpoint.push_back(t < 2.0 ? 40.0 : 60.0);
    const double tau = t - 2.0 - delay;
    const double unit =
        tau <= 0
            ? 0.0
            : 1 - std::exp(-zeta * wn * tau) *
                      (std::cos(wd * tau) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau));
    s.rpm.push_back(40.0 * gain + 20.0 * gain * unit + 0.05 * std::sin(37.0 * t));
    s.feed_psi.push_back(0.0);
  }
  return s;
}

struct Peer {
  double log_fit_s = 0, rock_fit_s = 0, step_fit_s = 0;
  double x = 0, wn = 0, x_r = 0, b_warren = 0;
  bool ok = false;
};

Peer RunPeer(std::size_t observations, int repeats) {
  const std::string command = "/usr/bin/python3 " + std::string(DRILLKIT_SOURCE_DIR) +
                              "/bench/peers/fit_peer.py " + std::to_string(observations) + " " +
                              std::to_string(repeats);
  Peer p;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return p;
  p.ok = std::fscanf(pipe, "%lf %lf %lf %lf %lf %lf %lf", &p.log_fit_s, &p.rock_fit_s,
                     &p.step_fit_s, &p.x, &p.wn, &p.x_r, &p.b_warren) == 7;
  p.ok = pclose(pipe) == 0 && p.ok;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const auto observations = static_cast<std::size_t>(argc > 1 ? std::atof(argv[1]) : 1e5);
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  std::printf("fit_bench: %zu observations, best of %d runs each\n", observations, repeats);

  drillkit::regression::ObservationTable table;
  Eigen::MatrixXd design(static_cast<Eigen::Index>(observations), 3);
  Eigen::VectorXd target(static_cast<Eigen::Index>(observations));
  for (std::size_t i = 0; i < observations; ++i) {
    drillkit::regression::Observation o;
    Observation(i, o.w, o.rpm, o.rate_ft_per_hr);
    o.rock = "rock";
    o.dist = 3.0 * std::pow(o.w, 0.75);
    o.rn_in_per_rev = o.rate_ft_per_hr / (5.0 * o.rpm);
    o.valid_fraction = 1.0;
    o.rpm_setpoint = std::nan("");
    const auto row = static_cast<Eigen::Index>(i);
    design(row, 0) = 1.0;
    design(row, 1) = std::log(o.w);
    design(row, 2) = std::log(o.rpm);
    target(row) = std::log(o.rate_ft_per_hr);
    table.logs.push_back("bench");
    table.rows.push_back(o);
  }
  // The rock fit on one thread, and on every core (the rate's fits beside P_dist's, the R
  // forms side by side: the same fits, checked to the bit).
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double log_fit = 1e30, rock_fit = 1e30, rock_fit_cores = 1e30, step_fit = 1e30, x = 0.0, wn = 0.0,
         x_r = 0.0, b_warren = 0.0;
  for (int k = 0; k < repeats; ++k) {
    auto start = Clock::now();
    const auto fit = drillkit::regression::FitLinear(design, target);
    log_fit = std::min(log_fit, Seconds(start));
    x = fit.coefficients(1);
    start = Clock::now();
    const auto rocks = drillkit::regression::FitSteadyState(table);
    rock_fit = std::min(rock_fit, Seconds(start));
    const drillkit::regression::RockFits& rock = rocks.rocks.at(0);
    if (!rock.rate.ok() || !rock.rate_linear.ok() || rock.alternatives.size() != 3) return 1;
    x_r = rock.rate_linear.Find("x")->value;
    b_warren = rock.alternatives[2].Find("b")->value;
    start = Clock::now();
    const auto on_cores = drillkit::regression::FitSteadyState(table, {}, cores);
    rock_fit_cores = std::min(rock_fit_cores, Seconds(start));
    const drillkit::regression::RockFits& same = on_cores.rocks.at(0);
    if (same.rate_linear.Find("x")->value != x_r ||
        same.alternatives[2].Find("b")->value != b_warren ||
        same.rate.Find("x")->value != rock.rate.Find("x")->value) {
      std::fprintf(stderr, "fit_bench: the fits on %d threads differ from one thread's\n", cores);
      return 1;
    }
  }
  const auto series = Step();
  for (int k = 0; k < repeats; ++k) {
    const auto start = Clock::now();
    const auto fit = drillkit::identification::FitRotaryActuator(series);
    step_fit = std::min(step_fit, Seconds(start));
    wn = fit.Rotary()->wn_rad_per_s.value;
  }
  const Peer peer = RunPeer(observations, repeats);
  std::printf("%-58s %12s %12s %8s\n", "fit", "drillkit (s)", "SciPy (s)", "ratio");
  const auto row = [&](const char* what, double ours, double theirs) {
    if (peer.ok) {
      std::printf("%-58s %12.5f %12.5f %7.1fx\n", what, ours, theirs, theirs / ours);
    } else {
      std::printf("%-58s %12.5f %12s\n", what, ours, "(no peer)");
    }
  };
  row("log power law, QR + standard errors vs lstsq", log_fit, peer.log_fit_s);
  row("whole rock fit (Huber rule, 4 R forms, P_dist, Warren)", rock_fit, peer.rock_fit_s);
  const std::string on_cores = "  the same on " + std::to_string(cores) + " threads (every core)";
  row(on_cores.c_str(), rock_fit_cores, peer.rock_fit_s);
  row("2nd order + delay, 10 s step at 200 Hz", step_fit, peer.step_fit_s);
  std::printf("  x: drillkit %.6f, SciPy %.6f; wn: drillkit %.4f, SciPy %.4f rad/s\n", x, peer.x,
              wn, peer.wn);
  std::printf("  R space: x drillkit %.9f, SciPy %.9f; Warren's b drillkit %.9f, SciPy %.9f\n", x_r,
              peer.x_r, b_warren, peer.b_warren);
  const std::string fit_command = std::string(DRILLKIT_BINARY) + " fit " + DRILLKIT_SOURCE_DIR +
                                  "/samples/logs/*.flac --strata " + DRILLKIT_SOURCE_DIR +
                                  "/samples/strata/synthetic-test-bench.json > /dev/null";
  double whole = 1e30;
  for (int k = 0; k < repeats; ++k) {
    const auto start = Clock::now();
    if (std::system(fit_command.c_str()) != 0) return 1;
    whole = std::min(whole, Seconds(start));
  }
  std::printf("%-58s %12.5f %12s\n", "drillkit fit on all of samples/logs/ (3 logs, 2.4 MB FLAC)",
              whole, "-");
  return 0;
}
