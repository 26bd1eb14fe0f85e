#include "model/drill_model.h"

#include <cctype>
#include <cmath>

#include "core/error.h"

namespace drillkit::model {

double PenetrationRateLaw::RateFtPerHr(double feed_psi, double speed_rpm) const {
  return K * std::pow(feed_psi, x) * std::pow(speed_rpm, y);  // eq. 5.2
}

double DisturbancePressureLaw::DistPsi(double feed_psi) const {
  return a * std::pow(feed_psi, b);  // table 5.4
}

double WarrenTorqueLaw::DistPsi(double feed_psi, double rn_in_per_rev) const {
  return (K1 + K2 * std::sqrt(rn_in_per_rev)) * feed_psi;  // eq. 5.7
}

const Rock& DrillModel::RockById(const std::string& rock_id) const {
  const auto it = rocks.find(rock_id);
  if (it == rocks.end()) throw Error("the model has no rock \"" + rock_id + "\"");
  return it->second;
}

const DisturbancePressureLaw& DrillModel::DisturbanceLaw(const std::string& rock_id) const {
  const Rock& rock = RockById(rock_id);
  if (!rock.disturbance_pressure) {
    throw Error("the model's rock \"" + rock_id +
                "\" holds its penetration-rate law alone (rate_only: no disturbance-pressure "
                "law was fitted), and P_dist is needed here");
  }
  return *rock.disturbance_pressure;
}

DrillModel InFeedPressure(const DrillModel& model,
                          const std::string& file,
                          const std::string& task) {
  if (model.w_quantity == WQuantity::kFeedPressure) return model;
  if (!model.rig.hydraulics) {
    throw InputError(file, "rig.hydraulics",
                     "expected feed_area_in2 and torque_ft_lbf_per_psi for " + task +
                         ", which drives the feed actuator in psi; this model's W is weight on "
                         "bit in klbf");
  }
  const double beta_klbf_per_psi = model.rig.hydraulics->WobKlbf(1.0);  // eq 4.9
  DrillModel in_psi = model;
  in_psi.w_quantity = WQuantity::kFeedPressure;
  for (auto& [id, rock] : in_psi.rocks) {
    PenetrationRateLaw& rate = rock.penetration_rate;
    rate.K *= std::pow(beta_klbf_per_psi, rate.x);
    if (rock.disturbance_pressure) {
      rock.disturbance_pressure->a *= std::pow(beta_klbf_per_psi, rock.disturbance_pressure->b);
    }
    if (rock.warren) {
      rock.warren->K1 *= beta_klbf_per_psi;
      rock.warren->K2 *= beta_klbf_per_psi;
    }
  }
  return in_psi;
}

bool IsRockId(const std::string& id) {
  if (id.empty()) return false;
  for (const char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

std::string RockIdFromName(const std::string& name) {
  std::string id;
  for (const char c : name) {
    const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if ((lower >= 'a' && lower <= 'z') || (lower >= '0' && lower <= '9')) {
      id += lower;
    } else if (!id.empty() && id.back() != '_') {
      id += '_';
    }
  }
  while (!id.empty() && id.back() == '_') id.pop_back();
  return id.empty() ? "rock" : id;
}

std::string DisplayName(const std::string& rock_id, const Rock& rock) {
  if (!rock.display_name.empty()) return rock.display_name;
  std::string name = rock_id;
  bool word_start = true;
  for (char& c : name) {
    if (c == '_') {
      c = ' ';
      word_start = true;
    } else {
      if (word_start) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      word_start = false;
    }
  }
  return name;
}

}  // namespace drillkit::model
