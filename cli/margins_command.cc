#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/plot.h"
#include "cli/table.h"
#include "control/loop.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "model/model_file.h"
#include "sim/scenario_file.h"

namespace drillkit::cli {
namespace {

struct MarginsOptions {
  std::string model_path;
  std::string scenario_path;
  std::vector<double> speeds_rpm;
  std::string csv_path;
  std::string plot_path;
};

std::string Margin(double value, int decimals) {
  return std::isinf(value) ? "inf" : Fixed(value, decimals);
}

void WriteCsv(const std::vector<control::MarginsCase>& cases, std::ostream& out) {
  out << "rock,rpm_setpoint,mode,feed_psi,speed_rpm,rn_in_per_rev,rot_psi,gain_scale,stable,"
         "spectral_radius,gain_margin_db,phase_crossover_hz,phase_margin_deg,gain_crossover_hz,"
         "delay_margin_s\n";
  for (const control::MarginsCase& c : cases) {
    const control::OperatingPoint& p = c.point;
    const control::Margins& m = c.margins;
    out << p.rock_id << ',' << p.rpm_setpoint << ',' << control::OperatingModeName(p.mode) << ','
        << p.feed_psi << ',' << p.speed_rpm << ',' << p.rn_in_per_rev << ',' << p.rot_psi << ','
        << p.gain_scale << ',' << (m.stable ? 1 : 0) << ',' << m.spectral_radius << ','
        << m.gain_margin_db << ',' << m.phase_crossover_hz << ',' << m.phase_margin_deg << ','
        << m.gain_crossover_hz << ',' << m.delay_margin_s << '\n';
  }
}

// A heat map of the gain margin, rocks down, speeds across; open loops left blank, margins
// clipped to +-20 dB so that the colour scale reads near zero.
std::string HeatMapSvg(const std::vector<control::MarginsCase>& cases,
                       const std::vector<std::string>& rocks,
                       const std::vector<double>& speeds,
                       const model::DrillModel& model,
                       const std::string& title) {
  std::string script = "set terminal svg size 900,420 font 'Sans,11' background '#ffffff'\n";
  script += "$margins << EOD\n";
  for (std::size_t r = 0; r < rocks.size(); ++r) {
    for (std::size_t s = 0; s < speeds.size(); ++s) {
      const control::MarginsCase& c = cases[r * speeds.size() + s];
      const double db =
          c.margins.open_loop ? NAN : std::clamp(c.margins.gain_margin_db, -20.0, 20.0);
      script += std::to_string(s) + ' ' + std::to_string(r) + ' ' +
                (std::isnan(db) ? std::string("NaN") : std::to_string(db)) + '\n';
    }
    script += '\n';
  }
  script += "EOD\n";
  script += "set title '" + title + "' noenhanced\n";
  script += "set xlabel 'rotary speed set-point (rev/min)'\nset cblabel 'gain margin (dB)'\n";
  script += "set palette defined (-20 '#b2182b', -0.01 '#f4a582', 0 '#d1e5f0', 20 '#2166ac')\n";
  script += "set cbrange [-20:20]\nset xtics (";
  for (std::size_t s = 0; s < speeds.size(); ++s) {
    script += (s ? ", '" : "'") + Fixed(speeds[s], 0) + "' " + std::to_string(s);
  }
  script += ")\nset ytics (";
  for (std::size_t r = 0; r < rocks.size(); ++r) {
    script += (r ? ", '" : "'") + model.RockById(rocks[r]).display_name + "' " + std::to_string(r);
  }
  script += ") noenhanced\nset xrange [-0.5:" + std::to_string(speeds.size() - 0.5) +
            "]\nset yrange [-0.5:" + std::to_string(rocks.size() - 0.5) + "]\n";
  script +=
      "plot $margins using 1:2:3 with image pixels notitle, "
      "$margins using 1:2:(valid(3) ? sprintf('%.1f', $3) : 'open') with labels notitle\n";
  return GnuplotSvg(script);
}

void RunMargins(const MarginsOptions& options) {
  if (!options.plot_path.empty()) CheckPlotPath(options.plot_path);
  const model::DrillModel model = ReadModelInFeedPressure(options.model_path, "the margins");
  const sim::Scenario scenario = sim::ReadScenarioForModel(options.scenario_path, model);
  const std::vector<std::string> rocks = scenario.strata.RockIds();
  const std::vector<control::MarginsCase> cases =
      control::MarginsGrid(model, rocks, options.speeds_rpm, scenario.controller, scenario.plant);
  if (!options.csv_path.empty()) {
    WriteFileAtomically(options.csv_path, [&](std::ostream& out) { WriteCsv(cases, out); });
  }
  if (!options.plot_path.empty()) {
    const std::string svg =
        HeatMapSvg(cases, rocks, options.speeds_rpm, model,
                   "Gain margin, " + scenario.name + " (" +
                       sim::ControllerKindName(scenario.controller.kind) + " controller)");
    WriteFileAtomically(options.plot_path, [&](std::ostream& out) { out << svg; });
  }

  std::cout << "Stability margins of scenario " << scenario.name << " ("
            << sim::ControllerKindName(scenario.controller.kind)
            << " controller), linearised at each rock's steady state\n";
  TextTable table({"rock", "N_ref (rpm)", "mode", "W (psi)", "R/N (in/rev)", "gain scale",
                   "gain margin (dB)", "at (Hz)", "phase margin (deg)", "at (Hz)",
                   "delay margin (s)", "closed loop"});
  for (const control::MarginsCase& c : cases) {
    const control::OperatingPoint& p = c.point;
    const control::Margins& m = c.margins;
    if (m.open_loop) {
      table.AddRow({p.rock_id, Fixed(p.rpm_setpoint, 0), "saturated", Fixed(p.feed_psi, 0),
                    Fixed(p.rn_in_per_rev, 3), "", "", "", "", "", "", "open (feed at its limit)"});
      continue;
    }
    table.AddRow({p.rock_id, Fixed(p.rpm_setpoint, 0), control::OperatingModeName(p.mode),
                  Fixed(p.feed_psi, 0), Fixed(p.rn_in_per_rev, 3), Fixed(p.gain_scale, 2),
                  Margin(m.gain_margin_db, 1), Fixed(m.phase_crossover_hz, 2),
                  Margin(m.phase_margin_deg, 1), Fixed(m.gain_crossover_hz, 2),
                  Margin(m.delay_margin_s, 3),
                  m.stable ? "stable" : "unstable (|pole| " + Fixed(m.spectral_radius, 3) + ")"});
  }
  table.Print(std::cout);
}

}  // namespace

void AddMarginsCommand(CLI::App& app) {
  auto options = std::make_shared<MarginsOptions>();
  CLI::App* margins = app.add_subcommand(
      "margins", "Gain and phase margins of the feed loop per rock and rotary speed");
  margins->add_option("--model", options->model_path, "Model file (drillkit.model/1)")->required();
  margins
      ->add_option("--scenario", options->scenario_path,
                   "Scenario file: its controller, plant settings and strata's rocks")
      ->required();
  options->speeds_rpm = {20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130};
  margins
      ->add_option("--rpm", options->speeds_rpm,
                   "Rotary speed set-points, comma-separated (default 20 to 130 by 10)")
      ->delimiter(',')
      ->check(Positive())
      ->check(CLI::Range(0.0, 1000.0));
  margins->add_option("-o,--output", options->csv_path, "Write the margins as CSV to this file");
  margins->add_option("--plot", options->plot_path, "Draw the gain-margin heat map (.svg)");
  margins->callback([options] { RunMargins(*options); });
}

}  // namespace drillkit::cli
