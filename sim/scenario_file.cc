#include "sim/scenario_file.h"

#include <filesystem>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/limits.h"

namespace drillkit::sim {
namespace {

constexpr int kMajorVersion = 1;

// The bounds of a scenario's settings (docs/formats.md, "Limits"): far past any drill's,
// close enough that no setting overflows the loop.
constexpr double kMaxGain = 1e9;
constexpr double kMaxPressurePsi = 1e5;

LoopSettings ReadLoop(const JsonNode& node, LoopSettings loop) {
  node.ExpectOnlyKeys({"kp", "ki", "kv", "error_filter_hz", "minor_filter_s", "minor_limit_psi"});
  loop.kp = node.At("kp").NumberIn(0.0, kMaxGain);
  loop.ki = node.At("ki").NumberIn(0.0, kMaxGain);
  loop.kv = node.At("kv").NumberIn(0.0, kMaxGain);
  if (const auto f = node.Find("error_filter_hz"))
    loop.error_filter_hz = f->NumberInHalfOpen(0.0, 1e6);
  if (const auto f = node.Find("minor_filter_s"))
    loop.minor_filter_s = f->NumberInHalfOpen(0.0, 1e3);
  if (const auto f = node.Find("minor_limit_psi")) {
    loop.minor_limit_psi = f->NumberInHalfOpen(0.0, kMaxPressurePsi);
  }
  return loop;
}

ScheduleSettings ReadSchedule(const JsonNode& node) {
  node.ExpectOnlyKeys({"reference_gain_in_per_rev_per_psi", "rock_known", "fallback_exponent",
                       "estimate_lag_s", "min_scale", "max_scale", "min_feed_psi", "rot_override",
                       "fallback_dist_exponent"});
  ScheduleSettings s;
  if (const auto v = node.Find("reference_gain_in_per_rev_per_psi")) {
    s.reference_gain_in_per_rev_per_psi = v->NumberInHalfOpen(0.0, 1.0);
  }
  if (const auto v = node.Find("rock_known")) s.rock_known = v->Boolean();
  if (const auto v = node.Find("fallback_exponent"))
    s.fallback_exponent = v->NumberInHalfOpen(0.0, 5.0);
  if (const auto v = node.Find("estimate_lag_s")) s.estimate_lag_s = v->NumberInHalfOpen(0.0, 1e3);
  if (const auto v = node.Find("min_scale")) {
    s.min_scale = v->PositiveNumber();
    if (s.min_scale > 1.0) v->Fail("expected a value in (0, 1]");
  }
  if (const auto v = node.Find("max_scale")) {
    s.max_scale = v->NumberInHalfOpen(0.0, 1e3);
    if (s.max_scale < 1.0) v->Fail("expected a value >= 1");
  }
  if (const auto v = node.Find("min_feed_psi"))
    s.min_feed_psi = v->NumberInHalfOpen(0.0, kMaxPressurePsi);
  if (const auto v = node.Find("rot_override")) s.rot_override = v->Boolean();
  if (const auto v = node.Find("fallback_dist_exponent")) {
    s.fallback_dist_exponent = v->NumberInHalfOpen(0.0, 5.0);
  }
  return s;
}

AdaptiveSettings ReadAdaptive(const JsonNode& node) {
  node.ExpectOnlyKeys({"forgetting", "min_exponent", "max_exponent", "excitation_ln_feed",
                       "initial_variance", "measurement_lag_s"});
  AdaptiveSettings a;
  if (const auto v = node.Find("forgetting")) {
    a.forgetting = v->PositiveNumber();
    if (a.forgetting > 1.0) v->Fail("expected a factor in (0, 1]");
  }
  if (const auto v = node.Find("min_exponent")) a.min_exponent = v->NumberInHalfOpen(0.0, 5.0);
  if (const auto v = node.Find("max_exponent")) {
    a.max_exponent = v->NumberInHalfOpen(0.0, 5.0);
    if (a.max_exponent < a.min_exponent) v->Fail("expected an exponent >= min_exponent");
  }
  if (const auto v = node.Find("excitation_ln_feed")) {
    a.excitation_ln_feed = v->NumberIn(0.0, 10.0);
  }
  if (const auto v = node.Find("initial_variance"))
    a.initial_variance = v->NumberInHalfOpen(0.0, 1e6);
  if (const auto v = node.Find("measurement_lag_s"))
    a.measurement_lag_s = v->NumberInHalfOpen(0.0, 1e3);
  return a;
}

FeedForwardSettings ReadFeedForward(const JsonNode& node) {
  node.ExpectOnlyKeys({"enabled", "lead_s", "depth_margin_ft", "interface_sd_margin"});
  FeedForwardSettings f;
  f.enabled = node.At("enabled").Boolean();
  if (const auto v = node.Find("lead_s")) f.lead_s = v->NumberInHalfOpen(0.0, 600.0);
  if (const auto v = node.Find("depth_margin_ft")) f.depth_margin_ft = v->NumberIn(0.0, 100.0);
  if (const auto v = node.Find("interface_sd_margin")) {
    f.interface_sd_margin = v->NumberIn(0.0, 100.0);
  }
  return f;
}

ControllerSettings ReadController(const JsonNode& node) {
  node.ExpectOnlyKeys({"kind", "period_s", "rn_preset_in_per_rev", "rn_hysteresis_in_per_rev",
                       "rot_max_psi", "rot_preset_psi", "feed_max_psi", "feed_min_psi", "rn_loop",
                       "rot_loop", "minor_loop", "integral_gain", "computation_delay_samples",
                       "schedule", "adaptive", "feed_forward", "rock_source", "recognition"});
  ControllerSettings c;
  if (const auto v = node.Find("rock_source")) {
    c.rock_source = v->Choice<RockSource>(
        {{"strata", RockSource::kStrata}, {"recognized", RockSource::kRecognized}});
  }
  if (const auto v = node.Find("recognition")) {
    v->ExpectOnlyKeys({"mean_layer_ft", "unknown_z", "unknown_prior", "default_sd_ln"});
    if (const auto f = v->Find("mean_layer_ft"))
      c.recognition.mean_layer_ft = f->NumberInHalfOpen(0.0, 1e4);
    if (const auto f = v->Find("unknown_z"))
      c.recognition.unknown_z = f->NumberInHalfOpen(0.0, 100.0);
    if (const auto f = v->Find("unknown_prior")) {
      c.recognition.unknown_prior = f->NumberInHalfOpen(0.0, 1.0);
      if (c.recognition.unknown_prior >= 1.0) f->Fail("expected a share in (0, 1)");
    }
    if (const auto f = v->Find("default_sd_ln")) {
      c.recognition.spreads.default_sd_ln = f->NumberInHalfOpen(0.0, 10.0);
    }
  }
  if (const auto v = node.Find("kind")) {
    c.kind = v->Choice<ControllerKind>({{"thesis", ControllerKind::kThesis},
                                        {"scheduled", ControllerKind::kScheduled},
                                        {"adaptive", ControllerKind::kAdaptive}});
  }
  if (const auto v = node.Find("schedule")) c.schedule = ReadSchedule(*v);
  if (const auto v = node.Find("adaptive")) c.adaptive = ReadAdaptive(*v);
  if (const auto v = node.Find("feed_forward")) c.feed_forward = ReadFeedForward(*v);
  if (const auto v = node.Find("period_s")) c.period_s = v->NumberInHalfOpen(0.0, 10.0);
  c.rn_preset_in_per_rev = node.At("rn_preset_in_per_rev").NumberInHalfOpen(0.0, 10.0);
  if (const auto v = node.Find("rn_hysteresis_in_per_rev")) {
    c.rn_hysteresis_in_per_rev = v->NumberIn(0.0, 10.0);
  }
  c.rot_max_psi = node.At("rot_max_psi").NumberInHalfOpen(0.0, kMaxPressurePsi);
  c.rot_preset_psi = node.At("rot_preset_psi").NumberInHalfOpen(0.0, kMaxPressurePsi);
  c.feed_max_psi = node.At("feed_max_psi").NumberInHalfOpen(0.0, kMaxPressurePsi);
  if (const auto v = node.Find("feed_min_psi")) c.feed_min_psi = v->NumberIn(0.0, kMaxPressurePsi);
  if (c.feed_max_psi <= c.feed_min_psi) {
    node.At("feed_max_psi").Fail("expected a pressure above feed_min_psi");
  }
  c.rn_loop = ReadLoop(node.At("rn_loop"), c.rn_loop);
  c.rot_loop = ReadLoop(node.At("rot_loop"), c.rot_loop);
  if (const auto v = node.Find("minor_loop")) {
    c.minor_loop =
        v->Choice<MinorLoop>({{"derivative", MinorLoop::kDerivative}, {"lag", MinorLoop::kLag}});
  }
  if (const auto v = node.Find("integral_gain")) {
    c.integral_gain = v->Choice<IntegralGain>(
        {{"per_second", IntegralGain::kPerSecond}, {"per_sample", IntegralGain::kPerSample}});
  }
  if (const auto v = node.Find("computation_delay_samples")) {
    const auto samples = v->Integer();
    if (samples < 0 || samples > 10) v->Fail("expected 0 to 10 samples");
    c.computation_delay_samples = static_cast<int>(samples);
  }
  return c;
}

PlantSettings ReadPlant(const JsonNode& node) {
  node.ExpectOnlyKeys({"step_s", "delay", "min_feed_psi", "min_speed_rpm", "measurement_lag_s",
                       "inertia_psi_per_rpm_per_s", "rate_noise_ft_per_hr", "dist_noise_psi",
                       "noise_seed"});
  PlantSettings p;
  if (const auto v = node.Find("step_s")) p.step_s = v->NumberIn(1e-6, 1.0);
  if (const auto v = node.Find("delay")) {
    p.delay =
        v->Choice<DelayMethod>({{"exact", DelayMethod::kExact}, {"pade4", DelayMethod::kPade4}});
  }
  if (const auto v = node.Find("min_feed_psi"))
    p.min_feed_psi = v->NumberInHalfOpen(0.0, kMaxPressurePsi);
  if (const auto v = node.Find("min_speed_rpm")) p.min_speed_rpm = v->NumberInHalfOpen(0.0, 1e3);
  if (const auto v = node.Find("measurement_lag_s"))
    p.measurement_lag_s = v->NumberInHalfOpen(0.0, 1e3);
  if (const auto v = node.Find("inertia_psi_per_rpm_per_s")) {
    p.inertia_psi_per_rpm_per_s = v->NumberIn(0.0, 1e3);
  }
  if (const auto v = node.Find("rate_noise_ft_per_hr"))
    p.rate_noise_ft_per_hr = v->NumberIn(0.0, 1e4);
  if (const auto v = node.Find("dist_noise_psi"))
    p.dist_noise_psi = v->NumberIn(0.0, kMaxPressurePsi);
  if (const auto v = node.Find("noise_seed")) {
    const auto seed = v->Integer();
    if (seed < 0) v->Fail("expected a seed >= 0");
    p.noise_seed = static_cast<std::uint64_t>(seed);
  }
  return p;
}

OperatorSchedule ReadOperator(const JsonNode& node) {
  node.ExpectOnlyKeys({"rpm_setpoint", "rpm_steps"});
  const double initial = node.At("rpm_setpoint").NumberIn(0.0, 1e3);
  std::vector<RpmStep> steps;
  if (const auto list = node.Find("rpm_steps")) {
    list->ForEachElement([&](const JsonNode& item) {
      item.ExpectOnlyKeys({"at_time_s", "at_depth_ft", "rpm"});
      RpmStep step;
      if (const auto t = item.Find("at_time_s")) step.at_time_s = t->NumberIn(0.0, kMaxRunSeconds);
      if (const auto d = item.Find("at_depth_ft")) step.at_depth_ft = d->NumberIn(-1e5, 1e5);
      if (step.at_time_s.has_value() == step.at_depth_ft.has_value()) {
        item.Fail("expected exactly one of at_time_s and at_depth_ft");
      }
      step.rpm = item.At("rpm").NumberIn(0.0, 1e3);
      steps.push_back(step);
    });
  }
  return OperatorSchedule(initial, std::move(steps));
}

// A strata column inline, or a path relative to the scenario file's folder.
model::Strata ReadStrata(const JsonNode& node, const std::string& file) {
  if (!node.raw().is_string()) return model::StrataFromJson(node);
  const std::filesystem::path relative = node.String();
  const std::filesystem::path path =
      relative.is_absolute() ? relative : std::filesystem::path(file).parent_path() / relative;
  return model::ReadStrataFile(path.string());
}

}  // namespace

Scenario ScenarioFromJson(const nlohmann::json& document, const std::string& file) {
  const JsonNode root(document, file);
  root.CheckSchema("scenario", kMajorVersion);
  root.ExpectOnlyKeys({"schema", "name", "description", "strata", "known_strata", "operator",
                       "controller", "plant", "start_depth_ft", "initial_feed_psi", "stop"});
  Scenario scenario;
  scenario.name = root.StringOr("name", std::filesystem::path(file).stem().string());
  scenario.description = root.StringOr("description", "");

  scenario.strata = ReadStrata(root.At("strata"), file);
  if (const auto known = root.Find("known_strata"))
    scenario.known_strata = ReadStrata(*known, file);
  scenario.schedule = ReadOperator(root.At("operator"));
  scenario.controller = ReadController(root.At("controller"));
  if (const auto plant = root.Find("plant")) scenario.plant = ReadPlant(*plant);
  scenario.start_depth_ft = scenario.strata.top_ft();
  if (const auto v = root.Find("start_depth_ft")) scenario.start_depth_ft = v->NumberIn(-1e5, 1e5);
  if (const auto v = root.Find("initial_feed_psi"))
    scenario.initial_feed_psi = v->NumberIn(0.0, kMaxPressurePsi);

  const JsonNode stop = root.At("stop");
  stop.ExpectOnlyKeys({"depth_ft", "time_s"});
  if (const auto depth = stop.Find("depth_ft")) {
    scenario.stop_depth_ft = depth->Number();
    if (!(*scenario.stop_depth_ft > scenario.start_depth_ft)) {
      depth->Fail("expected a stop depth below the start depth (" +
                  std::to_string(scenario.start_depth_ft) + " ft)");
    }
    if (*scenario.stop_depth_ft > scenario.strata.bottom_ft()) {
      depth->Fail("expected a stop depth within the strata (bottom " +
                  std::to_string(scenario.strata.bottom_ft()) + " ft)");
    }
  }
  if (const auto time = stop.Find("time_s")) {
    scenario.stop_time_s = time->NumberInHalfOpen(0.0, kMaxRunSeconds);
  }
  if (!stop.Has("depth_ft") && !stop.Has("time_s")) stop.Fail("expected depth_ft or time_s");

  const auto check = [&](const std::string& place, auto&& validate) {
    try {
      validate();
    } catch (const InputError&) {
      throw;
    } catch (const Error& error) {
      throw InputError(file, place, error.what());
    }
  };
  check("controller", [&] { scenario.controller.Validate(); });
  check("plant", [&] { scenario.plant.Validate(); });
  check("top level", [&] { scenario.Validate(); });
  return scenario;
}

Scenario ReadScenarioFile(const std::string& path) {
  return ScenarioFromJson(ReadJsonFile(path), path);
}

Scenario ReadScenarioForModel(const std::string& path, const model::DrillModel& model) {
  Scenario scenario = ReadScenarioFile(path);
  // The believed column may hold a rock the model lacks, as drillkit recognize writes it
  // ("unknown"); the plant's may not.
  const auto check = [&](const model::Strata& strata, const std::string& key) {
    for (std::size_t i = 0; i < strata.layers().size(); ++i) {
      const std::string& rock = strata.layers()[i].rock_id;
      if (!model.rocks.contains(rock) &&
          !(key == "known_strata" && rock == model::kUnknownRockId)) {
        throw InputError(path, key + " layers[" + std::to_string(i) + "].rock",
                         "unknown rock id \"" + rock + "\" (the model has no such rock)");
      }
    }
  };
  check(scenario.strata, "strata");
  if (scenario.known_strata) check(*scenario.known_strata, "known_strata");
  return scenario;
}

}  // namespace drillkit::sim
