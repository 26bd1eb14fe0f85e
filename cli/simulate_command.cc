#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/plot.h"
#include "cli/table.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/output_set.h"
#include "model/model_file.h"
#include "sim/run_summary.h"
#include "sim/scenario_file.h"

namespace drillkit::cli {
namespace {

struct SimulateOptions {
  std::string model_path;
  std::string plant_path;
  std::optional<double> rpm;
  std::string scenario_path;
  std::string csv_path;
  std::string plot_path;
  UnitSystem units = UnitSystem::kDrillkit;
};

void WriteRunCsv(const sim::SimulationResult& result,
                 const model::Strata& strata,
                 std::ostream& out) {
  out << "time_s,depth_ft,rock,rpm_setpoint,rpm,feed_demand_psi,feed_psi,rot_psi,dist_psi,"
         "rate_ft_per_hr,rn_in_per_rev,mode\n";
  out << std::setprecision(8);
  for (const sim::Sample& s : result.samples) {
    out << s.time_s << ',' << s.depth_ft << ',' << CsvField(strata.layers()[s.layer].rock_id) << ','
        << s.rpm_setpoint << ',' << s.rpm << ',' << s.feed_demand_psi << ',' << s.feed_psi << ','
        << s.rot_psi << ',' << s.dist_psi << ',' << s.rate_ft_per_hr << ',' << s.rn_in_per_rev
        << ',' << sim::ModeName(s.mode) << '\n';
  }
}

void PrintSummary(const sim::Scenario& scenario,
                  const sim::RunSummary& summary,
                  std::ostream& out) {
  out << "Scenario " << scenario.name << ": ";
  if (summary.reached_stop_depth) {
    out << "reached " << Fixed(summary.end_depth_ft, 2) << " ft in " << Fixed(summary.end_time_s, 1)
        << " s\n";
  } else {
    out << "stopped at " << Fixed(summary.end_time_s, 1) << " s at "
        << Fixed(summary.end_depth_ft, 2) << " ft (stop depth not reached)\n";
  }
  out << "\nMode switches\n";
  TextTable switches({"time (s)", "depth (ft)", "to"});
  for (const sim::ModeSwitch& s : summary.switches) {
    switches.AddRow({Fixed(s.time_s, 1), Fixed(s.depth_ft, 3),
                     s.to == sim::Mode::kRotationPressure ? "regulate P_rot" : "regulate R/N"});
  }
  switches.Print(out);
  if (!summary.rock_changes.empty()) {
    out << "\nThe rock at the bit as the controller recognised it (rock_source recognized)\n";
    TextTable changes({"time (s)", "depth (ft)", "believed rock", "probability"});
    for (const sim::RockChange& c : summary.rock_changes) {
      changes.AddRow({Fixed(c.time_s, 1), Fixed(c.depth_ft, 3), c.rock, Fixed(c.probability, 3)});
    }
    changes.Print(out);
  }
  out << "\nLayers (settled: means over the last third of each layer's time after its first "
         "10%; W p-p: mean 2 s peak-to-peak feed in the first -> last third)\n";
  TextTable layers({"rock", "top (ft)", "peak R/N", "at (ft)", "settled R/N", "W (psi)",
                    "P_rot (psi)", "P_rot mode", "oscillation", "W p-p (psi)"});
  for (const sim::LayerSummary& l : summary.layers) {
    layers.AddRow({l.rock_id, Fixed(l.top_ft, 2), Fixed(l.peak_rn_in_per_rev, 3),
                   Fixed(l.peak_rn_depth_ft, 3), Fixed(l.settled_rn_in_per_rev, 3),
                   Fixed(l.settled_feed_psi, 0), Fixed(l.settled_rot_psi, 0),
                   Fixed(100.0 * l.prot_mode_fraction, 0) + "%",
                   sim::OscillationName(l.oscillation),
                   Fixed(l.first_feed_ptp_psi, 0) + " -> " + Fixed(l.feed_ptp_psi, 0)});
  }
  layers.Print(out);
}

void RunSimulate(const SimulateOptions& options) {
  if (!options.plot_path.empty()) CheckPlotPath(options.plot_path);
  const model::DrillModel model = ReadModelInFeedPressure(options.model_path, "the simulator");
  sim::Scenario scenario = sim::ReadScenarioForModel(options.scenario_path, model);
  if (options.rpm) scenario.schedule = sim::OperatorSchedule(*options.rpm);
  const model::DrillModel plant =
      options.plant_path.empty() ? model
                                 : ReadModelInFeedPressure(options.plant_path, "the simulator");
  for (const model::Layer& layer : scenario.strata.layers()) {
    if (!plant.rocks.contains(layer.rock_id)) {
      throw InputError(options.plant_path, "rocks",
                       "expected the scenario's rock '" + layer.rock_id + "'");
    }
  }
  const sim::SimulationResult result = sim::Simulate(plant, model, scenario);
  const sim::RunSummary summary = sim::Summarize(result, scenario.strata);
  OutputSet outputs;
  if (!options.csv_path.empty()) {
    outputs.Write(options.csv_path, [&](std::ostream& out) {
      WriteCsvIn(options.units, out,
                 [&](std::ostream& csv) { WriteRunCsv(result, scenario.strata, csv); });
    });
  }
  if (!options.plot_path.empty()) PlotRun(result, scenario, plant, options.plot_path, outputs);
  outputs.Commit();
  PrintSummary(scenario, summary, std::cout);
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Run the drilling plant with the two-mode feed controller on a scenario");
  simulate->add_option("--model", options->model_path, "Model file (drillkit.model/1)")->required();
  simulate->add_option("--scenario", options->scenario_path, "Scenario file (drillkit.scenario/1)")
      ->required();
  simulate->add_option("--plant", options->plant_path,
                       "Drill this model's laws and actuators while the controller believes "
                       "--model's (a plant that is not what its model says; tune --write-misses)");
  simulate
      ->add_option("--rpm", options->rpm,
                   "A constant speed set-point in place of the scenario's operator, rev/min")
      ->check(CLI::NonNegativeNumber);
  simulate->add_option("-o,--output", options->csv_path,
                       "Write the 10 Hz time series as CSV to this file");
  AddUnitsOption(*simulate, options->units);
  simulate->add_option("--plot", options->plot_path,
                       "Draw the thesis-style figure to this .svg or .png file (gnuplot)");
  simulate->callback([options] { RunSimulate(*options); });
}

}  // namespace drillkit::cli
