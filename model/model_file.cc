#include "model/model_file.h"

#include <limits>

#include "core/atomic_file.h"
#include "core/json_reader.h"
#include "core/version.h"

namespace drillkit::model {
namespace {

constexpr int kMajorVersion = 1;

// The ranges a coefficient may take (docs/formats.md, "Model"): wide enough for any rig and
// rock a fit can give (the laws' exponents may come out slightly negative from a narrow
// range of W or N), narrow enough that every law stays finite over any rig's range.
constexpr double kMinCoefficient = 1e-12;
constexpr double kMaxCoefficient = 1e6;
constexpr double kMinExponent = -1.0;
constexpr double kMaxExponent = 5.0;
constexpr double kMaxWarren = 1e3;
constexpr double kMaxDelayS = 10.0;
constexpr double kMaxActuatorGain = 10.0;
constexpr double kMaxPressurePsi = 1e5;

FitStats ReadFitStats(const JsonNode& node) {
  FitStats fit;
  if (const auto r2 = node.Find("r2")) {
    const double value = r2->Number();
    if (value > 1.0) r2->Fail("expected R^2 <= 1, got " + r2->raw().dump());
    fit.r2 = value;
  }
  if (const auto n = node.Find("observations")) {
    const auto count = n->Integer();
    if (count < 0 || count > std::numeric_limits<int>::max()) {
      n->Fail("expected a count >= 0, got " + n->raw().dump());
    }
    fit.observations = static_cast<int>(count);
  }
  if (const auto discarded = node.Find("discarded_fraction")) {
    const double value = discarded->NonNegativeNumber();
    if (value > 1.0)
      discarded->Fail("expected a fraction in [0, 1], got " + discarded->raw().dump());
    fit.discarded_fraction = value;
  }
  if (const auto sd = node.Find("residual_sd_ln")) fit.residual_sd_ln = sd->NonNegativeNumber();
  return fit;
}

void WriteFitStats(const FitStats& fit, nlohmann::json& out) {
  if (fit.r2) out["r2"] = *fit.r2;
  if (fit.observations) out["observations"] = *fit.observations;
  if (fit.discarded_fraction) out["discarded_fraction"] = *fit.discarded_fraction;
  if (fit.residual_sd_ln) out["residual_sd_ln"] = *fit.residual_sd_ln;
}

Rock ReadRock(const JsonNode& node) {
  node.ExpectOnlyKeys({"name", "penetration_rate", "disturbance_pressure", "rate_only", "warren"});
  Rock rock;
  rock.display_name = node.StringOr("name", "");

  const JsonNode rate = node.At("penetration_rate");
  rate.ExpectOnlyKeys(
      {"K", "x", "y", "r2", "observations", "discarded_fraction", "residual_sd_ln"});
  rock.penetration_rate.K = rate.At("K").NumberIn(kMinCoefficient, kMaxCoefficient);
  rock.penetration_rate.x = rate.At("x").NumberIn(kMinExponent, kMaxExponent);
  rock.penetration_rate.y = rate.At("y").NumberIn(kMinExponent, kMaxExponent);
  rock.penetration_rate.fit = ReadFitStats(rate);

  const bool rate_only = node.Find("rate_only") && node.At("rate_only").Boolean();
  if (rate_only) {
    if (node.Has("disturbance_pressure")) {
      node.At("rate_only").Fail("expected no disturbance_pressure beside rate_only: true");
    }
  } else {
    if (!node.Has("disturbance_pressure")) {
      node.Fail(
          "expected disturbance_pressure, or rate_only: true for a rock that holds its "
          "penetration-rate law alone");
    }
    const JsonNode dist = node.At("disturbance_pressure");
    dist.ExpectOnlyKeys({"a", "b", "r2", "observations", "discarded_fraction", "residual_sd_ln"});
    DisturbancePressureLaw law;
    law.a = dist.At("a").NumberIn(kMinCoefficient, kMaxCoefficient);
    law.b = dist.At("b").NumberIn(kMinExponent, kMaxExponent);
    law.fit = ReadFitStats(dist);
    rock.disturbance_pressure = law;
  }

  if (const auto warren = node.Find("warren")) {
    warren->ExpectOnlyKeys({"K1", "K2", "r2", "observations", "discarded_fraction"});
    WarrenTorqueLaw law;
    law.K1 = warren->At("K1").NumberIn(-kMaxWarren, kMaxWarren);
    law.K2 = warren->At("K2").NumberIn(-kMaxWarren, kMaxWarren);
    law.fit = ReadFitStats(*warren);
    rock.warren = law;
  }
  return rock;
}

Provenance ReadProvenance(const JsonNode& node) {
  node.ExpectOnlyKeys({"source", "created", "drillkit_version", "inputs", "notes"});
  Provenance provenance;
  provenance.source = node.StringOr("source", "");
  provenance.created = node.StringOr("created", "");
  provenance.drillkit_version = node.StringOr("drillkit_version", "");
  provenance.notes = node.StringOr("notes", "");
  if (const auto inputs = node.Find("inputs")) {
    inputs->ForEachElement(
        [&](const JsonNode& input) { provenance.inputs.push_back(input.String()); });
  }
  return provenance;
}

}  // namespace

Hydraulics ReadHydraulics(const JsonNode& node) {
  node.ExpectOnlyKeys({"feed_area_in2", "torque_ft_lbf_per_psi"});
  return {node.At("feed_area_in2").NumberInHalfOpen(0.0, 1e4),
          node.At("torque_ft_lbf_per_psi").NumberInHalfOpen(0.0, 1e4)};
}

nlohmann::json HydraulicsToJson(const Hydraulics& hydraulics) {
  return {{"feed_area_in2", hydraulics.feed_area_in2},
          {"torque_ft_lbf_per_psi", hydraulics.torque_ft_lbf_per_psi}};
}

DrillModel ModelFromJson(const nlohmann::json& document, const std::string& file) {
  const JsonNode root(document, file);
  root.CheckSchema("model", kMajorVersion);
  root.ExpectOnlyKeys({"schema", "w_quantity", "rocks", "rotation_friction", "rotary_droop",
                       "actuators", "rig", "provenance"});
  DrillModel model;
  if (const auto w = root.Find("w_quantity")) {
    model.w_quantity = w->Choice<WQuantity>(
        {{"feed_pressure", WQuantity::kFeedPressure}, {"weight_on_bit", WQuantity::kWeightOnBit}});
  }

  const JsonNode rocks = root.At("rocks");
  rocks.ForEachMember([&](const std::string& id, const JsonNode& rock) {
    if (!IsRockId(id)) {
      rock.Fail("expected a rock id of lower-case letters, digits and underscores");
    }
    model.rocks.emplace(id, ReadRock(rock));
  });
  if (model.rocks.empty()) rocks.Fail("expected at least one rock");

  const JsonNode friction = root.At("rotation_friction");
  friction.ExpectOnlyKeys(
      {"offset_psi", "per_rpm_psi", "r2", "observations", "discarded_fraction"});
  model.rotation_friction.offset_psi = friction.At("offset_psi").NumberIn(-1e4, 1e4);
  model.rotation_friction.per_rpm_psi = friction.At("per_rpm_psi").NumberIn(-100.0, 100.0);
  model.rotation_friction.fit = ReadFitStats(friction);

  const JsonNode droop = root.At("rotary_droop");
  droop.ExpectOnlyKeys({"rpm_per_psi"});
  model.rotary_droop.rpm_per_psi = droop.At("rpm_per_psi").NumberIn(0.0, 1.0);

  const JsonNode actuators = root.At("actuators");
  actuators.ExpectOnlyKeys({"rotary", "feed"});
  const JsonNode rotary = actuators.At("rotary");
  rotary.ExpectOnlyKeys({"wn_rad_per_s", "zeta", "delay_s", "gain"});
  model.rotary_actuator.wn_rad_per_s = rotary.At("wn_rad_per_s").NumberInHalfOpen(0.0, 1e3);
  model.rotary_actuator.zeta = rotary.At("zeta").NumberInHalfOpen(0.0, 5.0);
  model.rotary_actuator.delay_s = rotary.At("delay_s").NumberIn(0.0, kMaxDelayS);
  model.rotary_actuator.gain = rotary.At("gain").NumberInHalfOpen(0.0, kMaxActuatorGain);
  const JsonNode feed = actuators.At("feed");
  feed.ExpectOnlyKeys({"tau_s", "delay_s", "gain"});
  model.feed_actuator.tau_s = feed.At("tau_s").NumberIn(1e-3, 100.0);
  model.feed_actuator.delay_s = feed.At("delay_s").NumberIn(0.0, kMaxDelayS);
  model.feed_actuator.gain = feed.At("gain").NumberInHalfOpen(0.0, kMaxActuatorGain);

  const JsonNode rig = root.At("rig");
  rig.ExpectOnlyKeys({"bit_diameter_in", "longest_insert_in", "rod_length_ft",
                      "rotary_speed_limit_rpm", "max_feed_psi", "relief_valve_psi", "hydraulics"});
  model.rig.bit_diameter_in = rig.At("bit_diameter_in").NumberInHalfOpen(0.0, 60.0);
  model.rig.longest_insert_in = rig.At("longest_insert_in").NumberInHalfOpen(0.0, 10.0);
  model.rig.rod_length_ft = rig.At("rod_length_ft").NumberInHalfOpen(0.0, 200.0);
  model.rig.rotary_speed_limit_rpm = rig.At("rotary_speed_limit_rpm").NumberInHalfOpen(0.0, 1e3);
  model.rig.max_feed_psi = rig.At("max_feed_psi").NumberInHalfOpen(0.0, kMaxPressurePsi);
  model.rig.relief_valve_psi = rig.At("relief_valve_psi").NumberInHalfOpen(0.0, kMaxPressurePsi);
  if (const auto hydraulics = rig.Find("hydraulics"))
    model.rig.hydraulics = ReadHydraulics(*hydraulics);

  if (const auto provenance = root.Find("provenance")) {
    model.provenance = ReadProvenance(*provenance);
  }
  return model;
}

DrillModel ReadModelFile(const std::string& path) {
  return ModelFromJson(ReadJsonFile(path), path);
}

nlohmann::json ModelToJson(const DrillModel& model) {
  nlohmann::json out;
  out["schema"] = "drillkit.model/" + std::to_string(kMajorVersion);
  if (model.w_quantity == WQuantity::kWeightOnBit) out["w_quantity"] = "weight_on_bit";
  nlohmann::json rocks = nlohmann::json::object();
  for (const auto& [id, rock] : model.rocks) {
    nlohmann::json entry;
    if (!rock.display_name.empty()) entry["name"] = rock.display_name;
    nlohmann::json rate = {{"K", rock.penetration_rate.K},
                           {"x", rock.penetration_rate.x},
                           {"y", rock.penetration_rate.y}};
    WriteFitStats(rock.penetration_rate.fit, rate);
    entry["penetration_rate"] = rate;
    if (rock.disturbance_pressure) {
      const DisturbancePressureLaw& law = *rock.disturbance_pressure;
      nlohmann::json dist = {{"a", law.a}, {"b", law.b}};
      WriteFitStats(law.fit, dist);
      entry["disturbance_pressure"] = dist;
    } else {
      entry["rate_only"] = true;
    }
    if (rock.warren) {
      nlohmann::json warren = {{"K1", rock.warren->K1}, {"K2", rock.warren->K2}};
      WriteFitStats(rock.warren->fit, warren);
      entry["warren"] = warren;
    }
    rocks[id] = entry;
  }
  out["rocks"] = rocks;
  nlohmann::json friction = {{"offset_psi", model.rotation_friction.offset_psi},
                             {"per_rpm_psi", model.rotation_friction.per_rpm_psi}};
  WriteFitStats(model.rotation_friction.fit, friction);
  out["rotation_friction"] = friction;
  out["rotary_droop"] = {{"rpm_per_psi", model.rotary_droop.rpm_per_psi}};
  out["actuators"] = {{"rotary",
                       {{"wn_rad_per_s", model.rotary_actuator.wn_rad_per_s},
                        {"zeta", model.rotary_actuator.zeta},
                        {"delay_s", model.rotary_actuator.delay_s},
                        {"gain", model.rotary_actuator.gain}}},
                      {"feed",
                       {{"tau_s", model.feed_actuator.tau_s},
                        {"delay_s", model.feed_actuator.delay_s},
                        {"gain", model.feed_actuator.gain}}}};
  out["rig"] = {{"bit_diameter_in", model.rig.bit_diameter_in},
                {"longest_insert_in", model.rig.longest_insert_in},
                {"rod_length_ft", model.rig.rod_length_ft},
                {"rotary_speed_limit_rpm", model.rig.rotary_speed_limit_rpm},
                {"max_feed_psi", model.rig.max_feed_psi},
                {"relief_valve_psi", model.rig.relief_valve_psi}};
  if (model.rig.hydraulics) out["rig"]["hydraulics"] = HydraulicsToJson(*model.rig.hydraulics);
  const Provenance& p = model.provenance;
  out["provenance"] = {
      {"source", p.source},
      {"created", p.created},
      {"drillkit_version",
       p.drillkit_version.empty() ? std::string(drillkit::kVersion) : p.drillkit_version},
      {"inputs", p.inputs},
      {"notes", p.notes}};
  return out;
}

void WriteModelFile(const std::string& path, const DrillModel& model) {
  const nlohmann::json document = ModelToJson(model);
  WriteFileAtomically(path, [&](std::ostream& out) { out << document.dump(2) << '\n'; });
}

}  // namespace drillkit::model
