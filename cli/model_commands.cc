#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/table.h"
#include "model/model_file.h"
#include "model/strata.h"

namespace drillkit::cli {
namespace {

std::string Percent(const std::optional<double>& fraction) {
  return fraction ? Fixed(100.0 * *fraction, 2) : "-";
}

std::string R2(const std::optional<double>& r2, int decimals) {
  return r2 ? Fixed(*r2, decimals) : "-";
}

std::string Signed(double value) {
  return (value < 0 ? " - " : " + ") + Significant(value < 0 ? -value : value, 6);
}

void PrintModel(const model::DrillModel& model, std::ostream& out) {
  const bool wob = model.w_quantity == model::WQuantity::kWeightOnBit;
  const std::string w_unit = wob ? "klbf" : "psi";
  if (wob) out << "W is weight on bit (klbf); P_rot and P_dist are rotation pressures (psi)\n";
  out << "Penetration rate, R = K W^x N^y (R ft/hr, W " << w_unit << ", N rev/min; table 5.1)\n";
  TextTable rate({"Rock type", "R fit", "R^2", "% data discarded"});
  for (const auto& [id, rock] : model.rocks) {
    const auto& law = rock.penetration_rate;
    rate.AddRow(
        {model::DisplayName(id, rock),
         "R = " + Significant(law.K) + " W^" + Significant(law.x) + " N^" + Significant(law.y),
         R2(law.fit.r2, 3), Percent(law.fit.discarded_fraction)});
  }
  rate.Print(out);

  out << "\nPenetration per revolution, R/N = K W^x N^(y-1) / 5 (in/rev; table 5.2)\n";
  TextTable rn({"Rock type", "R/N", "W burying the inserts at 120 rev/min"});
  for (const auto& [id, rock] : model.rocks) {
    const auto& law = rock.penetration_rate;
    // R/N [in/rev] = R [ft/hr] / (5 N [rev/min]); solve R/N = longest insert for W.
    const double speed_rpm = 120.0;
    const double w =
        std::pow(model.rig.longest_insert_in * 5.0 / (law.K * std::pow(speed_rpm, law.y - 1.0)),
                 1.0 / law.x);
    rn.AddRow({model::DisplayName(id, rock),
               "R/N = " + Significant(law.K / 5.0, 4) + " W^" + Significant(law.x) + " N^" +
                   Significant(law.y - 1.0, 4),
               (wob ? Significant(w, 4) : Fixed(w, 0)) + " " + w_unit});
  }
  rn.Print(out);

  out << "\nDisturbance pressure, Warren's model P_dist = [K1 + K2 sqrt(R/N)] W (table 5.3)\n";
  TextTable warren({"Rock type", "P_dist", "R^2"});
  for (const auto& [id, rock] : model.rocks) {
    if (!rock.warren) {
      warren.AddRow({model::DisplayName(id, rock), "not fitted", "-"});
      continue;
    }
    warren.AddRow(
        {model::DisplayName(id, rock),
         "P_dist = [" + Significant(rock.warren->K1) + Signed(rock.warren->K2) + " sqrt(R/N)] W",
         R2(rock.warren->fit.r2, 2)});
  }
  warren.Print(out);

  out << "\nDisturbance pressure, P_dist = a W^b (P_dist psi, W " << w_unit << "; table 5.4)\n";
  TextTable dist({"Rock type", "P_dist", "R^2", "% data discarded"});
  for (const auto& [id, rock] : model.rocks) {
    if (!rock.disturbance_pressure) {
      dist.AddRow({model::DisplayName(id, rock), "not fitted (rate_only)", "-", "-"});
      continue;
    }
    const auto& law = *rock.disturbance_pressure;
    dist.AddRow({model::DisplayName(id, rock),
                 "P_dist = " + Significant(law.a) + " W^" + Significant(law.b), R2(law.fit.r2, 2),
                 Percent(law.fit.discarded_fraction)});
  }
  dist.Print(out);

  const auto& friction = model.rotation_friction;
  const auto& rotary = model.rotary_actuator;
  const auto& feed = model.feed_actuator;
  const auto& rig = model.rig;
  out << "\nRotation friction (bit in air, eq 5.9): P_rot = " << Significant(friction.offset_psi)
      << " + " << Significant(friction.per_rpm_psi) << " N psi\n"
      << "Rotary droop (eq 6.3): N = N_no_load - " << Significant(model.rotary_droop.rpm_per_psi)
      << " P_rot rev/min\n"
      << "Rotary actuator (eq 6.2): wn " << Significant(rotary.wn_rad_per_s) << " rad/s, zeta "
      << Significant(rotary.zeta) << ", delay " << Significant(rotary.delay_s) << " s, gain "
      << Significant(rotary.gain) << "\n"
      << "Feed actuator (eq 6.4): tau " << Significant(feed.tau_s) << " s, delay "
      << Significant(feed.delay_s) << " s, gain " << Significant(feed.gain) << "\n"
      << "Rig: bit " << Significant(rig.bit_diameter_in) << " in, longest insert "
      << Significant(rig.longest_insert_in) << " in, rod " << Significant(rig.rod_length_ft)
      << " ft, rotary limit " << Significant(rig.rotary_speed_limit_rpm) << " rev/min, feed limit "
      << Significant(rig.max_feed_psi) << " psi, relief valve " << Significant(rig.relief_valve_psi)
      << " psi\n";
  if (const auto& h = rig.hydraulics) {
    out << "Rig hydraulics: W_bit = " << Significant(h->WobKlbf(1.0))
        << " klbf per psi of feed (eq 4.9, feed area " << Significant(h->feed_area_in2)
        << " in^2), T = " << Significant(h->torque_ft_lbf_per_psi)
        << " ft-lbf per psi of rotation (K_p, eq 4.12)\n";
  } else if (wob) {
    out << "Rig hydraulics: none (simulate, validate, margins and tune need them to run a "
           "weight-on-bit model)\n";
  }
  if (!model.provenance.source.empty()) {
    out << "Provenance: " << model.provenance.source << "\n";
  }
}

void PrintStrata(const model::Strata& strata, std::ostream& out) {
  if (!strata.description().empty()) out << strata.description() << "\n\n";
  TextTable table({"Top (ft)", "Bottom (ft)", "Thickness (ft)", "Rock"});
  for (const auto& layer : strata.layers()) {
    table.AddRow({Fixed(layer.top_ft, 2), Fixed(layer.bottom_ft, 2),
                  Fixed(layer.bottom_ft - layer.top_ft, 2), layer.rock_id});
  }
  table.Print(out);
}

}  // namespace

model::DrillModel ReadModelInFeedPressure(const std::string& path, const std::string& task) {
  const model::DrillModel model = model::ReadModelFile(path);
  if (model.w_quantity == model::WQuantity::kWeightOnBit && model.rig.hydraulics) {
    std::cerr << "drillkit: " << path
              << ": W is weight on bit; run as feed pressure through rig.hydraulics, W_bit = "
              << Significant(model.rig.hydraulics->WobKlbf(1.0)) << " klbf per psi (eq 4.9)\n";
  }
  return model::InFeedPressure(model, path, task);
}

void AddModelCommands(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "Drill model (coefficient) files");
  model->require_subcommand(1);
  CLI::App* check = model->add_subcommand(
      "check", "Validate a drillkit.model/1 file and print its coefficients like tables 5.1-5.4");
  auto file = std::make_shared<std::string>();
  check->add_option("FILE", *file, "Model file (drillkit.model/1 JSON)")->required();
  check->callback([file] { PrintModel(model::ReadModelFile(*file), std::cout); });
}

void AddStrataCommands(CLI::App& app) {
  CLI::App* strata = app.add_subcommand("strata", "Strata (rock column) files");
  strata->require_subcommand(1);
  CLI::App* check =
      strata->add_subcommand("check", "Validate a drillkit.strata/1 file and print its layers");
  auto file = std::make_shared<std::string>();
  check->add_option("FILE", *file, "Strata file (drillkit.strata/1 JSON)")->required();
  check->callback([file] { PrintStrata(model::ReadStrataFile(*file), std::cout); });
}

}  // namespace drillkit::cli
