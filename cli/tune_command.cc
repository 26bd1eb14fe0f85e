#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/table.h"
#include "control/loop.h"
#include "control/tune.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "sim/scenario_file.h"

namespace drillkit::cli {
namespace {

struct TuneOptions {
  std::string model_path;
  std::vector<std::string> scenario_paths;
  std::string kind = "scheduled";
  std::vector<double> gains;
  int threads = 2;
  int refine = 40;
  std::string output_path;
  std::string template_path;
  std::string report_path;
};

// The scenario files named: a directory stands for its *.json files, in name order.
std::vector<std::string> ScenarioFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& path : paths) {
    if (!std::filesystem::is_directory(path)) {
      files.push_back(path);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& entry : std::filesystem::directory_iterator(path)) {
      if (entry.path().extension() == ".json") inside.push_back(entry.path().string());
    }
    if (inside.empty()) throw InputError(path, "directory", "expected scenario files (*.json)");
    std::sort(inside.begin(), inside.end());
    files.insert(files.end(), inside.begin(), inside.end());
  }
  return files;
}

// The worst margins over every rock of every scenario at its initial speed set-point.
struct WorstMargins {
  double gain_margin_db = std::numeric_limits<double>::infinity();
  std::string gain_margin_at;
  double phase_margin_deg = std::numeric_limits<double>::infinity();
  std::string phase_margin_at;
};

WorstMargins MarginsOver(const model::DrillModel& model,
                         const std::vector<sim::Scenario>& scenarios,
                         sim::ControllerKind kind,
                         const control::Gains& gains) {
  WorstMargins worst;
  for (sim::Scenario scenario : scenarios) {
    scenario.controller = control::WithGains(scenario.controller, kind, gains);
    const double rpm = scenario.schedule.initial_rpm();
    for (const model::Layer& layer : scenario.strata.layers()) {
      const control::OperatingPoint point = control::FindOperatingPoint(
          model, layer.rock_id, rpm, scenario.controller, scenario.plant);
      const control::Margins m =
          control::LinearLoop(model, point, scenario.controller, scenario.plant).ComputeMargins();
      if (m.open_loop) continue;
      const std::string at = layer.rock_id + " at " + Fixed(rpm, 0) + " rev/min";
      if (m.gain_margin_db < worst.gain_margin_db) {
        worst.gain_margin_db = m.gain_margin_db;
        worst.gain_margin_at = at;
      }
      if (m.phase_margin_deg < worst.phase_margin_deg) {
        worst.phase_margin_deg = m.phase_margin_deg;
        worst.phase_margin_at = at;
      }
    }
  }
  return worst;
}

void WriteReport(const control::Evaluation& e, std::ostream& out) {
  out << "scenario,rn_error_in_per_rev,overshoot_in_per_rev,prot_over_s,rate_lost_fraction,"
         "feed_ptp_psi,settled_error_in_per_rev,cost,meets_targets\n";
  for (const control::CaseCost& c : e.cases) {
    out << c.scenario << ',' << c.rn_error_in_per_rev << ',' << c.overshoot_in_per_rev << ','
        << c.prot_over_s << ',' << c.rate_lost_fraction << ',' << c.feed_ptp_psi << ','
        << c.settled_error_in_per_rev << ',' << c.cost << ',' << (c.meets_targets ? 1 : 0) << '\n';
  }
}

// The template scenario with the kind and gains put in; a strata path is rewritten to stay
// right from the output's folder.
void WriteTunedScenario(const std::string& template_path,
                        const std::string& output_path,
                        sim::ControllerKind kind,
                        const control::Evaluation& best,
                        std::size_t scenario_count) {
  std::ifstream in(template_path);
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(in);
  if (doc.contains("strata") && doc["strata"].is_string()) {
    const std::filesystem::path strata = doc["strata"].get<std::string>();
    if (strata.is_relative()) {
      const auto absolute =
          std::filesystem::absolute(std::filesystem::path(template_path).parent_path() / strata);
      const auto out_dir =
          std::filesystem::absolute(std::filesystem::path(output_path)).parent_path();
      doc["strata"] = std::filesystem::relative(absolute, out_dir).string();
    }
  }
  doc["name"] = std::filesystem::path(output_path).stem().string();
  doc["description"] = std::string("R/N gains of the ") + sim::ControllerKindName(kind) +
                       " controller found by drillkit tune over " + std::to_string(scenario_count) +
                       " scenarios (mean cost " + Fixed(best.cost, 3) + "), on " +
                       std::filesystem::path(template_path).filename().string() + ".";
  doc["controller"]["kind"] = sim::ControllerKindName(kind);
  const auto tenths = [](double gain) { return std::round(10.0 * gain) / 10.0; };
  doc["controller"]["rn_loop"]["kp"] = tenths(best.gains.kp);
  doc["controller"]["rn_loop"]["ki"] = tenths(best.gains.ki);
  doc["controller"]["rn_loop"]["kv"] = tenths(best.gains.kv);
  WriteFileAtomically(output_path, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

void PrintEvaluation(const control::Evaluation& e, std::ostream& out) {
  const auto n = static_cast<double>(e.cases.size());
  double rn = 0, over = 0, prot = 0, rate = 0, swing = 0, settled = 0;
  const control::CaseCost* worst_swing = &e.cases.front();
  const control::CaseCost* worst_prot = &e.cases.front();
  const control::CaseCost* worst_settled = &e.cases.front();
  int meeting = 0;
  for (const control::CaseCost& c : e.cases) {
    rn += c.rn_error_in_per_rev / n;
    over += c.overshoot_in_per_rev / n;
    prot += c.prot_over_s / n;
    rate += c.rate_lost_fraction / n;
    swing += c.feed_ptp_psi / n;
    settled += c.settled_error_in_per_rev / n;
    if (c.feed_ptp_psi > worst_swing->feed_ptp_psi) worst_swing = &c;
    if (c.prot_over_s > worst_prot->prot_over_s) worst_prot = &c;
    if (c.settled_error_in_per_rev > worst_settled->settled_error_in_per_rev) worst_settled = &c;
    meeting += c.meets_targets ? 1 : 0;
  }
  out << "Cost breakdown over " << e.cases.size() << " scenarios (mean; worst)\n";
  TextTable table({"term", "mean", "worst", "worst in"});
  table.AddRow({"R/N error where regulated (in/rev)", Fixed(rn, 4), "", ""});
  table.AddRow({"R/N overshoot (in/rev)", Fixed(over, 3), "", ""});
  table.AddRow({"P_rot above its maximum, per layer (s)", Fixed(prot, 2),
                Fixed(worst_prot->prot_over_s, 1),
                worst_prot->prot_over_s > 0.0 ? worst_prot->scenario : ""});
  table.AddRow({"penetration rate lost (%)", Fixed(100.0 * rate, 2), "", ""});
  table.AddRow({"settled feed swing (psi p-p)", Fixed(swing, 0),
                Fixed(worst_swing->feed_ptp_psi, 0),
                worst_swing->feed_ptp_psi > 0.0 ? worst_swing->scenario : ""});
  table.AddRow({"settled R/N off the preset (in/rev)", Fixed(settled, 4),
                Fixed(worst_settled->settled_error_in_per_rev, 3),
                worst_settled->settled_error_in_per_rev > 0.0 ? worst_settled->scenario : ""});
  table.AddRow({"cost", Fixed(e.cost, 3), "", ""});
  table.Print(out);
  out << "Targets (settled swing < 50 psi, settled R/N within 0.02 in/rev where the rock allows, "
         "P_rot over its maximum <= 1 s, rate lost <= 5 % of what the constraints allow): met in "
      << meeting << " of " << e.cases.size() << " scenarios\n";
  for (const control::CaseCost& c : e.cases) {
    if (c.meets_targets) continue;
    out << "  missed: " << c.scenario << " (swing " << Fixed(c.feed_ptp_psi, 0) << " psi, R/N off "
        << Fixed(c.settled_error_in_per_rev, 3) << ", P_rot over " << Fixed(c.prot_over_s, 1)
        << " s, rate lost " << Fixed(100.0 * c.rate_lost_fraction, 1) << " %)\n";
  }
}

void RunTune(const TuneOptions& options) {
  const model::DrillModel model = ReadModelInFeedPressure(options.model_path, "tune");
  const sim::ControllerKind kind = options.kind == "thesis"     ? sim::ControllerKind::kThesis
                                   : options.kind == "adaptive" ? sim::ControllerKind::kAdaptive
                                                                : sim::ControllerKind::kScheduled;
  const std::vector<std::string> files = ScenarioFiles(options.scenario_paths);
  std::vector<sim::Scenario> scenarios;
  for (const std::string& file : files) scenarios.push_back(sim::ReadScenarioForModel(file, model));
  if (!options.output_path.empty() && !options.template_path.empty()) {
    sim::ReadScenarioForModel(options.template_path, model);
  }

  control::TuneSettings settings;
  settings.kind = kind;
  settings.threads = options.threads;
  settings.refine_evaluations = options.refine;
  const auto started = std::chrono::steady_clock::now();
  control::Evaluation best;
  int evaluations = 1;
  if (!options.gains.empty()) {
    best = control::Evaluate(model, scenarios, kind,
                             {options.gains[0], options.gains[1], options.gains[2]},
                             settings.weights, options.threads);
  } else {
    const control::TuneResult result =
        control::Tune(model, scenarios, settings, [&](const control::Evaluation& e, int count) {
          std::cerr << "\revaluation " << count << ": kp " << Fixed(e.gains.kp, 0) << " ki "
                    << Fixed(e.gains.ki, 0) << " kv " << Fixed(e.gains.kv, 0) << " cost "
                    << Fixed(e.cost, 3) << "        " << std::flush;
        });
    std::cerr << '\n';
    best = result.best;
    evaluations = result.evaluations;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  if (!options.report_path.empty()) {
    WriteFileAtomically(options.report_path, [&](std::ostream& out) { WriteReport(best, out); });
  }
  if (!options.output_path.empty()) {
    WriteTunedScenario(options.template_path.empty() ? files.front() : options.template_path,
                       options.output_path, kind, best, scenarios.size());
  }

  std::cout << (options.gains.empty() ? "Tuned" : "Evaluated") << " the "
            << sim::ControllerKindName(kind) << " controller on " << scenarios.size()
            << " scenarios: " << evaluations << " evaluations, "
            << static_cast<long>(evaluations) * static_cast<long>(scenarios.size())
            << " simulations in " << Fixed(seconds, 1) << " s on " << options.threads
            << " threads\n";
  std::cout << "R/N gains: kp " << Fixed(best.gains.kp, 1) << ", ki " << Fixed(best.gains.ki, 1)
            << ", kv " << Fixed(best.gains.kv, 1) << "\n";
  const WorstMargins margins = MarginsOver(model, scenarios, kind, best.gains);
  std::cout << "Smallest margins: gain " << Fixed(margins.gain_margin_db, 1) << " dB ("
            << margins.gain_margin_at << "), phase " << Fixed(margins.phase_margin_deg, 1)
            << " deg (" << margins.phase_margin_at << ")\n";
  PrintEvaluation(best, std::cout);
  if (!options.output_path.empty())
    std::cout << "Wrote " << DisplayPath(options.output_path) << '\n';
}

}  // namespace

void AddTuneCommand(CLI::App& app) {
  auto options = std::make_shared<TuneOptions>();
  CLI::App* tune = app.add_subcommand(
      "tune", "Search the R/N loop's gains over a set of scenarios, on both cores");
  tune->add_option("--model", options->model_path, "Model file (drillkit.model/1)")->required();
  tune->add_option("--scenarios", options->scenario_paths,
                   "Scenario files, or directories of them (e.g. samples/scenarios/robust)")
      ->required();
  tune->add_option("--kind", options->kind,
                   "Controller kind: scheduled (default), thesis, adaptive")
      ->check(CLI::IsMember({"scheduled", "thesis", "adaptive"}));
  tune->add_option("--gains", options->gains,
                   "Evaluate these R/N gains KP,KI,KV instead of searching")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::NonNegativeNumber);
  options->threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tune->add_option("--threads", options->threads, "Simulation threads (default: every core)")
      ->check(CLI::Range(1, 256));
  tune->add_option("--refine", options->refine,
                   "Nelder-Mead evaluations after the coarse grid (default 40)")
      ->check(CLI::Range(0, 10000));
  tune->add_option("-o,--output", options->output_path,
                   "Write the best gains into a copy of the template scenario here");
  tune->add_option("--template", options->template_path,
                   "Scenario to copy for --output (default: the first scenario)");
  tune->add_option("--report", options->report_path, "Write every scenario's cost terms as CSV");
  tune->callback([options] { RunTune(*options); });
}

}  // namespace drillkit::cli
