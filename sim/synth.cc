#include "sim/synth.h"

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"
#include "core/limits.h"
#include "core/settings_check.h"
#include "filters/state_space.h"
#include "sim/plant.h"

namespace drillkit::sim {
namespace {

// A 4th-order Butterworth high-pass at `corner_hz`, sampled at `rate_hz`: the vibration
// channels' "nothing below 10 Hz" (section 4.2).
filters::DiscreteStateSpace VibrationFilter(double corner_hz, double rate_hz) {
  const double w = 2.0 * std::numbers::pi * corner_hz;
  // s^4 / (s^4 + 2.6131 w s^3 + 3.4142 w^2 s^2 + 2.6131 w^3 s + w^4).
  const double a1 =
      2.0 * (std::cos(std::numbers::pi / 8.0) + std::cos(3.0 * std::numbers::pi / 8.0));
  const double a2 = 2.0 + std::sqrt(2.0);
  Eigen::VectorXd num = Eigen::VectorXd::Zero(5);
  num[0] = 1.0;
  Eigen::VectorXd den(5);
  den << 1.0, a1 * w, a2 * w * w, a1 * w * w * w, w * w * w * w;
  return filters::DiscretizeZeroOrderHold(filters::TransferFunctionToStateSpace(num, den),
                                          1.0 / rate_hz);
}

class Run {
 public:
  Run(const model::DrillModel& model,
      const model::Strata& strata,
      const Protocol& protocol,
      const SynthSettings& settings,
      const std::function<void(const FieldFrame&)>& sink)
      : model_(model),
        strata_(strata),
        protocol_(protocol),
        settings_(settings),
        sink_(sink),
        plant_(model, strata, PlantSettings{}),
        vibration_filter_(VibrationFilter(settings.vibration_corner_hz, protocol.sample_rate_hz)),
        random_(settings.seed) {
    const double ratio = 1.0 / (protocol.sample_rate_hz * plant_.settings().step_s);
    steps_per_sample_ = std::lround(ratio);
    if (steps_per_sample_ < 1 || std::abs(ratio - static_cast<double>(steps_per_sample_)) > 1e-9) {
      throw Error("the recording rate must divide the plant's 1 kHz step");
    }
    const double rod = model.rig.rod_length_ft;
    rods_ =
        static_cast<int>(std::floor((protocol.start_depth_ft + settings.deck_height_ft) / rod)) + 1;
    truth_.initial_rods = rods_;
    truth_.deck_height_ft = settings.deck_height_ft;
    inputs_ = {protocol.drilling_rpm, protocol.drilling_feed_psi, true};
    state_ = plant_.Initial(protocol.start_depth_ft, protocol.drilling_rpm, 0.0);
    for (auto& x : vibration_state_) x = Eigen::VectorXd::Zero(vibration_filter_.Phi.rows());
  }

  SynthTruth Go() {
    for (std::size_t t = 0; t < protocol_.tests.size(); ++t) RunTest(static_cast<int>(t));
    if (protocol_.end_depth_ft >= 0.0) DrillTo(protocol_.end_depth_ft);
    DrillFor(5.0);
    truth_.duration_s = time_s_;
    truth_.end_depth_ft = state_.depth_ft;
    return truth_;
  }

 private:
  double Travel() const {
    return state_.depth_ft - ((rods_ - 1) * model_.rig.rod_length_ft - settings_.deck_height_ft);
  }

  // One recording interval with inputs_ held; head_rate moves the head while off rock.
  void Sample(double head_rate_ft_per_s = 0.0) {
    for (long k = 0; k < steps_per_sample_; ++k) plant_.Advance(state_, inputs_);
    const double dt = 1.0 / protocol_.sample_rate_hz;
    time_s_ += dt;
    head_offset_ft_ += head_rate_ft_per_s * dt;
    std::normal_distribution<double> unit(0.0, 1.0);
    FieldFrame f;
    f.time_s = time_s_;
    f.feed_psi = state_.feed_psi;
    f.rot_psi = state_.rot_psi;
    f.rpm = state_.speed_rpm;
    const bool drilling = inputs_.bit_on_rock && state_.speed_rpm > 1.0 && state_.feed_psi > 50.0;
    ripple_phase_ += 2.0 * std::numbers::pi * 3.0 * state_.speed_rpm / 60.0 * dt;
    f.head_travel_ft = Travel() + head_offset_ft_ +
                       (drilling ? settings_.ripple_ft * std::sin(ripple_phase_) : 0.0);
    f.rpm_setpoint = inputs_.rpm_ref;
    f.feed_setpoint_psi = inputs_.feed_ref_psi;
    const double scale = drilling ? settings_.vibration_g_per_kpsi_rpm100 *
                                        (state_.feed_psi / 1000.0) * (state_.speed_rpm / 100.0)
                                  : 0.02;
    double* axes[3] = {&f.vibration_axial_g, &f.vibration_transverse_g,
                       &f.vibration_longitudinal_g};
    for (int a = 0; a < 3; ++a) {
      const double input = scale * unit(random_);
      Eigen::VectorXd& x = vibration_state_[a];
      *axes[a] = vibration_filter_.C.dot(x) + vibration_filter_.D * input;
      x = vibration_filter_.Phi * x + vibration_filter_.Gamma * input;
    }
    const bool dead =
        protocol_.bailing_air_dies_at_s >= 0.0 && time_s_ >= protocol_.bailing_air_dies_at_s;
    if (!dead) {
      bailing_air_psi_ = (drilling ? settings_.bailing_air_psi : 0.5 * settings_.bailing_air_psi) +
                         settings_.bailing_air_noise_psi * unit(random_);
    }
    f.bailing_air_psi = dead ? 0.0 : bailing_air_psi_;
    f.bailing_air_dead = dead;
    sink_(f);
  }

  void HoldFor(double seconds, double head_rate_ft_per_s = 0.0) {
    const long samples = std::lround(seconds * protocol_.sample_rate_hz);
    for (long k = 0; k < samples; ++k) Sample(head_rate_ft_per_s);
  }

  // The head travels back up the mast, a rod is connected, the head picks the string up.
  void RodChange() {
    RodChangeTruth change;
    change.start_s = time_s_;
    change.hole_depth_ft = state_.depth_ft;
    const PlantInputs drilling = inputs_;
    inputs_ = {0.0, 0.0, false};
    const double travel = Travel();
    HoldFor(travel / settings_.head_speed_ft_per_s, -settings_.head_speed_ft_per_s);
    HoldFor(settings_.rod_change_pause_s, 0.0);
    ++rods_;
    head_offset_ft_ = 0.0;  // the head now carries the longer string from the top
    change.end_s = time_s_;
    change.rods_after = rods_;
    truth_.rod_changes.push_back(change);
    inputs_ = drilling;
  }

  void DrillFor(double seconds) {
    inputs_ = {protocol_.drilling_rpm, protocol_.drilling_feed_psi, true};
    const long samples = std::lround(seconds * protocol_.sample_rate_hz);
    for (long k = 0; k < samples; ++k) {
      if (Travel() >= model_.rig.rod_length_ft) RodChange();
      Sample();
    }
  }

  void DrillTo(double depth_ft) {
    inputs_ = {protocol_.drilling_rpm, protocol_.drilling_feed_psi, true};
    while (state_.depth_ft < depth_ft) {
      if (time_s_ > kMaxRunSeconds) {
        throw Error("the protocol's end_depth_ft of " + std::to_string(depth_ft) +
                    " ft is not reached within drillkit's limit of " +
                    std::to_string(kMaxRunSeconds) + " s for one run (the bit is at " +
                    std::to_string(state_.depth_ft) + " ft)");
      }
      if (Travel() >= model_.rig.rod_length_ft) RodChange();
      Sample();
    }
  }

  // Drills normally until the head reaches the bottom of its travel, then changes the rod.
  void DrillToRodChange() {
    inputs_ = {protocol_.drilling_rpm, protocol_.drilling_feed_psi, true};
    while (Travel() < model_.rig.rod_length_ft) Sample();
    RodChange();
  }

  double SteadyRotPsi(const std::string& rock_id, double feed_psi, double rpm) const {
    const double k = model_.rotary_droop.rpm_per_psi;
    const auto& f = model_.rotation_friction;
    const double dist = model_.DisturbanceLaw(rock_id).DistPsi(feed_psi);
    const double n = (rpm - k * (f.offset_psi + dist)) / (1.0 + k * f.per_rpm_psi);
    return f.offset_psi + f.per_rpm_psi * n + dist;
  }

  void RunTest(int index) {
    const ProtocolTest& test = protocol_.tests[static_cast<std::size_t>(index)];
    if (!test.rock.empty()) {
      const model::Layer* target = nullptr;
      for (const model::Layer& layer : strata_.layers()) {
        if (layer.rock_id == test.rock &&
            layer.bottom_ft > state_.depth_ft + protocol_.rock_margin_ft) {
          target = &layer;
          break;
        }
      }
      if (target == nullptr) {
        throw Error("protocol test " + std::to_string(index) + ": no " + test.rock +
                    " below the bit at " + std::to_string(state_.depth_ft) + " ft");
      }
      inputs_ = {protocol_.drilling_rpm, protocol_.drilling_feed_psi, true};
      while (state_.depth_ft < target->top_ft + protocol_.rock_margin_ft) {
        if (Travel() >= model_.rig.rod_length_ft) RodChange();
        Sample();
      }
    }
    const bool in_air = test.kind == ProtocolTest::Kind::kRotaryStepsInAir;
    if (in_air) {
      inputs_ = {test.steps.front(), 0.0, false};
      HoldFor(settings_.lift_ft / settings_.head_speed_ft_per_s, -settings_.head_speed_ft_per_s);
    }
    for (std::size_t s = 0; s < test.steps.size(); ++s) {
      PlantInputs next;
      switch (test.kind) {
        case ProtocolTest::Kind::kFeedSteps:
          next = {test.rpm, test.steps[s], true};
          break;
        case ProtocolTest::Kind::kSpeedSteps:
          next = {test.steps[s], test.feed_psi, true};
          break;
        case ProtocolTest::Kind::kRotaryStepsInAir:
          next = {test.steps[s], 0.0, false};
          break;
        case ProtocolTest::Kind::kFeedStepsNoRotation:
          next = {0.0, test.steps[s], true};
          break;
      }
      const std::string rock_id = strata_.LayerAt(state_.depth_ft).rock_id;
      if (next.bit_on_rock && next.rpm_ref > 0.0) {
        const double rot = SteadyRotPsi(rock_id, next.feed_ref_psi,
                                        std::min(next.rpm_ref, model_.rig.rotary_speed_limit_rpm));
        if (rot >= model_.rig.relief_valve_psi) {
          truth_.skipped.push_back("test " + std::to_string(index) + " state " + std::to_string(s) +
                                   " and after: P_rot would reach " + std::to_string(rot) +
                                   " psi, the relief valve");
          break;
        }
      }
      if (next.bit_on_rock && next.rpm_ref > 0.0) {
        // A state must not straddle a rod change: fill up the rod first if it would.
        const model::Rock& rock = model_.RockById(rock_id);
        const double advance_ft =
            rock.penetration_rate.RateFtPerHr(next.feed_ref_psi, next.rpm_ref) * test.state_s /
            3600.0;
        if (Travel() + advance_ft + 0.2 >= model_.rig.rod_length_ft) {
          DrillToRodChange();
        }
      }
      StateTruth truth;
      truth.test = index;
      truth.kind = test.kind;
      truth.start_s = time_s_;
      truth.feed_setpoint_psi = next.feed_ref_psi;
      truth.rpm_setpoint = next.rpm_ref;
      truth.bit_on_rock = next.bit_on_rock;
      inputs_ = next;
      HoldFor(test.state_s);
      truth.end_s = time_s_;
      truth.rock = strata_.LayerAt(state_.depth_ft).rock_id;
      truth.feed_psi = state_.feed_psi;
      truth.rpm = state_.speed_rpm;
      truth.rot_psi = state_.rot_psi;
      truth.dist_psi = state_.dist_psi;
      truth.rate_ft_per_hr = state_.rate_ft_per_hr;
      truth.depth_ft = state_.depth_ft;
      truth_.states.push_back(truth);
    }
    if (in_air) {
      inputs_ = {protocol_.drilling_rpm, 0.0, false};
      HoldFor(settings_.lift_ft / settings_.head_speed_ft_per_s, settings_.head_speed_ft_per_s);
      head_offset_ft_ = 0.0;
    }
  }

  const model::DrillModel& model_;
  const model::Strata& strata_;
  const Protocol& protocol_;
  SynthSettings settings_;
  const std::function<void(const FieldFrame&)>& sink_;
  Plant plant_;
  PlantState state_;
  PlantInputs inputs_;
  filters::DiscreteStateSpace vibration_filter_;
  Eigen::VectorXd vibration_state_[3];
  std::mt19937_64 random_;
  long steps_per_sample_ = 1;
  int rods_ = 1;
  double time_s_ = 0.0;
  // The head's travel beyond where the bit on bottom puts it: negative while it is up the
  // mast for a rod change or a test in air.
  double head_offset_ft_ = 0.0;
  double ripple_phase_ = 0.0;
  double bailing_air_psi_ = 0.0;
  SynthTruth truth_;
};

}  // namespace

SynthTruth Synthesize(const model::DrillModel& model,
                      const model::Strata& strata,
                      const Protocol& protocol,
                      const SynthSettings& settings,
                      const std::function<void(const FieldFrame&)>& sink) {
  settings.Validate();
  return Run(model, strata, protocol, settings, sink).Go();
}

void SynthSettings::Validate() const {
  SettingsCheck("synth")
      .NonNegative(deck_height_ft, "deck_height_ft")
      .Positive(head_speed_ft_per_s, "head_speed_ft_per_s")
      .NonNegative(rod_change_pause_s, "rod_change_pause_s")
      .Positive(lift_ft, "lift_ft")
      .NonNegative(ripple_ft, "ripple_ft")
      .NonNegative(vibration_g_per_kpsi_rpm100, "vibration_g_per_kpsi_rpm100")
      .Positive(vibration_corner_hz, "vibration_corner_hz")
      .NonNegative(bailing_air_psi, "bailing_air_psi")
      .NonNegative(bailing_air_noise_psi, "bailing_air_noise_psi");
}

}  // namespace drillkit::sim
