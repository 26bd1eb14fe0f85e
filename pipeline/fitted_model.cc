#include "pipeline/fitted_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>

#include "core/error.h"
#include "core/number_format.h"
#include "core/settings_check.h"
#include "core/sha256.h"
#include "core/standard_io.h"
#include "core/version.h"

namespace drillkit::pipeline {
namespace {

std::string Now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return text;
}

// The rocks' laws in place of the base's; returns the ids of the rocks the fits decided.
std::set<std::string> PlaceRocks(const regression::SteadyStateFits& fits,
                                 const ModelBuildSettings& s,
                                 FittedModel& out) {
  model::DrillModel& m = out.model;
  std::set<std::string> fitted;
  std::map<std::string, std::string> name_of_id;
  for (const auto& r : fits.rocks) {
    // A valid id from whatever the table calls the rock, unique in the model; the table's
    // name stays the rock's display name.
    std::string id = model::RockIdFromName(r.rock);
    for (int n = 2; name_of_id.count(id) && name_of_id[id] != r.rock; ++n) {
      id = model::RockIdFromName(r.rock) + "_" + std::to_string(n);
    }
    name_of_id[id] = r.rock;
    const bool in_base = m.rocks.count(id) > 0;
    const std::optional<regression::PowerLawEstimates> law = r.PowerLaw();
    const std::string unfit =
        !law      ? "its penetration-rate law: " + r.rate.skipped
        : !law->y ? std::string("y not determined: its observations hold one rotary speed")
                  : std::string();
    if (!unfit.empty()) {
      // The base's laws stand in where the base has the rock; otherwise it is lost, and said.
      if (in_base) {
        out.from_base.push_back("rock " + id + " (" + unfit + ")");
        fitted.insert(id);
      } else {
        out.not_written.push_back(r.rock + " (" + unfit + ")");
      }
      continue;
    }
    model::Rock rock = in_base ? m.rocks.at(id) : model::Rock{};
    if (r.rock != id && r.rock != model::DisplayName(id, model::Rock{})) rock.display_name = r.rock;
    rock.penetration_rate = {
        regression::RateK(r.rate, s.smearing),  // eq 5.2
        law->x.value,
        law->y->value,
        {r.rate.r2, r.rate.observations, r.rate.discarded_fraction, r.rate.residual_sd}};
    if (const auto dist = r.Disturbance()) {
      rock.disturbance_pressure = model::DisturbancePressureLaw{
          std::exp(dist->ln_a.value),
          dist->b.value,
          {r.disturbance.r2, r.disturbance.observations, r.disturbance.discarded_fraction,
           r.disturbance.residual_sd}};
    } else if (in_base && rock.disturbance_pressure) {
      out.from_base.push_back("rock " + id + " disturbance-pressure law (" + r.disturbance.skipped +
                              ")");
    } else {
      rock.disturbance_pressure.reset();
      out.rate_only.push_back(id + " (" + r.disturbance.skipped + ")");
    }
    if (const auto warren = r.Warren()) {
      rock.warren = model::WarrenTorqueLaw{
          warren->k1.value,
          warren->k2.value,
          {r.warren_torque.r2, r.warren_torque.observations, 0.0, std::nullopt}};
    } else {
      rock.warren.reset();
    }
    m.rocks[id] = rock;
    fitted.insert(id);
  }
  return fitted;
}

// The friction line, the droop and the actuators in place of the base's.
void PlaceMachine(const regression::SteadyStateFits& fits,
                  const ObservedLogs& observed,
                  const IdentifiedActuators& actuators,
                  FittedModel& out) {
  model::DrillModel& m = out.model;
  if (observed.friction_fit) {
    m.rotation_friction = observed.friction_fit->line;
  } else {
    out.from_base.push_back("rotation_friction");
  }
  if (const auto k = fits.DroopK()) {
    m.rotary_droop.rpm_per_psi = std::max(0.0, k->value);
  } else {
    out.from_base.push_back("rotary_droop");
  }
  if (const auto r = actuators.rotary ? actuators.rotary->Rotary() : std::nullopt) {
    // In air the droop and the friction line scale the speed by 1 / (1 + k c1) (eqs 6.3,
    // 5.9): the actuator's own gain is the fitted one times (1 + k c1).
    m.rotary_actuator = {
        r->wn_rad_per_s.value, r->zeta.value, r->delay_s.value,
        r->gain.value * (1.0 + m.rotary_droop.rpm_per_psi * m.rotation_friction.per_rpm_psi)};
  } else {
    out.from_base.push_back("rotary actuator");
  }
  if (const auto f = actuators.feed ? actuators.feed->Feed() : std::nullopt) {
    m.feed_actuator.tau_s = f->tau_s.value;
    if (!actuators.feed->delay_assumed) {
      m.feed_actuator.delay_s = f->delay_s.value;
      m.feed_actuator.gain = f->gain.value;
    } else {
      out.from_base.push_back("feed actuator delay and gain (no feed set-point recorded)");
    }
  } else {
    out.from_base.push_back("feed actuator");
  }
  if (observed.hydraulics) {
    m.rig.hydraulics = observed.hydraulics;
    out.from_base.push_back("rig (its hydraulics from the channel map)");
  } else {
    out.from_base.push_back("rig");
  }
}

}  // namespace

FittedModel BuildModel(const model::DrillModel& base,
                       const regression::SteadyStateFits& fits,
                       const ObservedLogs& observed,
                       const IdentifiedActuators& actuators,
                       const ModelBuildSettings& s) {
  s.Validate();
  FittedModel out{base, {}, {}, {}};
  model::DrillModel& m = out.model;
  const model::WQuantity w = observed.table.quantities.w == acquisition::Quantity::kFeedPressure
                                 ? model::WQuantity::kFeedPressure
                                 : model::WQuantity::kWeightOnBit;
  if (w != m.w_quantity) {
    // The base's laws are in another W: none of them can stand beside the fitted ones.
    m.rocks.clear();
    m.w_quantity = w;
  }
  const std::set<std::string> fitted = PlaceRocks(fits, s, out);
  if (m.rocks.empty()) {
    throw NoResultError(s.output_path +
                        ": not written: no rock's penetration-rate law could "
                        "be fitted, and the base has none in this W: " +
                        Joined(out.not_written, "; "));
  }
  for (const auto& [id, rock] : m.rocks) {
    if (!fitted.count(id)) out.from_base.push_back("rock " + id);
  }
  std::set<std::string> unobserved = s.strata_rocks;
  for (const auto& r : fits.rocks) unobserved.erase(r.rock);
  for (const std::string& rock : unobserved) {
    if (!m.rocks.count(rock)) {
      out.not_written.push_back(rock + " (no observation of it in the logs, none in the base)");
    }
  }
  PlaceMachine(fits, observed, actuators, out);
  m.provenance.source = "drillkit fit";
  m.provenance.created = Now();
  m.provenance.drillkit_version = kVersion;
  m.provenance.inputs.clear();
  for (const std::string& path : s.inputs)
    m.provenance.inputs.push_back(DisplayPath(path) + " sha256:" + Sha256OfFile(path));
  m.provenance.notes = "Settings: outlier rule " + Significant(s.outlier_sigma) +
                       " robust sigmas (Huber, k 1.345), buried inserts " +
                       (s.discard_buried_inserts ? "discarded" : "kept") + ", smearing " +
                       (s.smearing ? "applied to K" : "not applied") + ". From the base model " +
                       s.base_path + ": " + Joined(out.from_base, ", ") + ".";
  return out;
}

void ModelBuildSettings::Validate() const {
  SettingsCheck("model build").Positive(outlier_sigma, "outlier_sigma");
}

}  // namespace drillkit::pipeline
