#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/table.h"
#include "control/ensemble.h"
#include "control/loop.h"
#include "control/tune.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/output_set.h"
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
  int ensemble = 0;  // plants to tune on; 0: the scenarios on the model itself
  int holdout = 200;
  std::string perturb = "default";
  std::uint64_t seed = 1;
  std::string misses_dir;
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

// One evaluation under its name in the report and the breakdown: "scenarios" for a plain
// tune, "tuning", "reporting" and "thesis" (the thesis's controller on the reporting set)
// for an ensemble tune. `cases` gives each run's plant description.
struct NamedEvaluation {
  std::string name;
  const control::Evaluation* evaluation;
  const std::vector<control::TuneCase>* cases;
};

void WriteReport(const std::vector<NamedEvaluation>& sets, std::ostream& out) {
  WriteCsvRecord(out,
                 {"set", "scenario", "rn_error_in_per_rev", "overshoot_in_per_rev", "prot_over_s",
                  "stall_s", "rate_lost_fraction", "feed_ptp_psi", "settled_error_in_per_rev",
                  "drilled_s", "cost", "meets_targets", "missed", "plant"});
  for (const NamedEvaluation& set : sets) {
    for (std::size_t i = 0; i < set.evaluation->cases.size(); ++i) {
      const control::CaseCost& c = set.evaluation->cases[i];
      std::string missed;
      for (const control::Miss& m : control::MissedTargets(c)) {
        missed += (missed.empty() ? "" : "; ") + m.Text();
      }
      const auto number = [](double v) { return Significant(v, 6); };
      WriteCsvRecord(
          out, {set.name, c.scenario, number(c.rn_error_in_per_rev), number(c.overshoot_in_per_rev),
                number(c.prot_over_s), number(c.stall_s), number(c.rate_lost_fraction),
                number(c.feed_ptp_psi), number(c.settled_error_in_per_rev), number(c.simulated_s),
                number(c.cost), c.meets_targets ? "1" : "0", missed, (*set.cases)[i].description});
    }
  }
}

// What a scenario written from a template changes in it.
struct ScenarioEdit {
  sim::ControllerKind kind = sim::ControllerKind::kScheduled;
  control::Gains gains;
  bool gains_in_tenths = true;  // as a tuned scenario states them; false: exactly as run
  std::string description;
  std::optional<double> rpm;  // a constant speed set-point in place of the template's operator
};

// The template scenario with the edit put in; a strata path is rewritten to stay right from
// the output's folder.
void WriteScenarioFrom(const std::string& template_path,
                       const std::string& output_path,
                       const ScenarioEdit& edit,
                       OutputSet& outputs) {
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
  std::string name = std::filesystem::path(output_path).stem().string();
  if (name.ends_with(".scenario")) name.resize(name.size() - std::string(".scenario").size());
  doc["name"] = name;
  doc["description"] = edit.description;
  if (edit.rpm) doc["operator"] = {{"rpm_setpoint", *edit.rpm}};
  doc["controller"]["kind"] = sim::ControllerKindName(edit.kind);
  const auto written = [&](double gain) {
    return edit.gains_in_tenths ? std::round(10.0 * gain) / 10.0 : gain;
  };
  doc["controller"]["rn_loop"]["kp"] = written(edit.gains.kp);
  doc["controller"]["rn_loop"]["ki"] = written(edit.gains.ki);
  doc["controller"]["rn_loop"]["kv"] = written(edit.gains.kv);
  outputs.Write(output_path, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

// Each reporting run that missed a target, as a plant model and a scenario that `drillkit
// simulate --model MODEL --plant P --scenario S` runs again exactly.
void WriteMisses(const std::string& dir,
                 const std::vector<std::string>& files,
                 const std::vector<control::TuneCase>& reporting,
                 const control::Evaluation& reported,
                 sim::ControllerKind kind,
                 OutputSet& outputs) {
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < reporting.size(); ++i) {
    const control::CaseCost& c = reported.cases[i];
    if (c.meets_targets) continue;
    const std::string stem =
        (std::filesystem::path(dir) / ("report-" + std::to_string(i))).string();
    model::DrillModel plant = reporting[i].plant;
    plant.provenance.notes =
        "A plant drawn around the model by drillkit tune --ensemble: " + reporting[i].description;
    outputs.Write(stem + ".plant.json",
                  [&](std::ostream& out) { out << model::ModelToJson(plant).dump(2) << '\n'; });
    std::string why;
    for (const control::Miss& m : control::MissedTargets(c))
      why += (why.empty() ? "" : ", ") + m.Text();
    WriteScenarioFrom(files[i % files.size()], stem + ".scenario.json",
                      {kind, reported.gains, false, c.scenario + ": missed " + why,
                       reporting[i].scenario.schedule.initial_rpm()},
                      outputs);
  }
}

// The means and worst cases of an evaluation's terms.
struct Breakdown {
  struct Term {
    double mean = 0.0;
    double worst = 0.0;
    std::string worst_in;
  };
  Term rn, overshoot, prot, stall, rate, swing, settled;
  int meeting = 0;
  std::map<std::string, int> missed_by;  // how many runs missed each target
};

Breakdown BreakdownOf(const control::Evaluation& e) {
  Breakdown b;
  const auto n = static_cast<double>(e.cases.size());
  const auto add = [n](Breakdown::Term& term, double value, const std::string& scenario) {
    term.mean += value / n;
    if (value > term.worst) {
      term.worst = value;
      term.worst_in = scenario;
    }
  };
  for (const control::CaseCost& c : e.cases) {
    add(b.rn, c.rn_error_in_per_rev, c.scenario);
    add(b.overshoot, c.overshoot_in_per_rev, c.scenario);
    add(b.prot, c.prot_over_s, c.scenario);
    add(b.stall, c.stall_s, c.scenario);
    add(b.rate, 100.0 * c.rate_lost_fraction, c.scenario);
    add(b.swing, c.feed_ptp_psi, c.scenario);
    add(b.settled, c.settled_error_in_per_rev, c.scenario);
    b.meeting += c.meets_targets ? 1 : 0;
    for (const control::Miss& missed : control::MissedTargets(c)) ++b.missed_by[missed.target];
  }
  return b;
}

// The cost terms of each evaluation side by side (mean and worst); with one evaluation, where
// each worst happened.
void PrintBreakdowns(const std::vector<NamedEvaluation>& sets, std::ostream& out) {
  std::vector<Breakdown> breakdowns;
  std::vector<std::string> header = {"term"};
  for (const NamedEvaluation& set : sets) {
    breakdowns.push_back(BreakdownOf(*set.evaluation));
    const std::string prefix = sets.size() > 1 ? set.name + " " : "";
    header.push_back(prefix + "mean");
    header.push_back(prefix + "worst");
  }
  const bool one = sets.size() == 1;
  if (one) header.push_back("worst in");
  TextTable table(header);
  const auto row = [&](const std::string& name, Breakdown::Term Breakdown::*term, int decimals) {
    std::vector<std::string> cells = {name};
    for (const Breakdown& b : breakdowns) {
      cells.push_back(Fixed((b.*term).mean, decimals));
      cells.push_back(Fixed((b.*term).worst, decimals));
    }
    if (one) cells.push_back((breakdowns.front().*term).worst_in);
    table.AddRow(cells);
  };
  row("R/N error where regulated (in/rev)", &Breakdown::rn, 4);
  row("R/N overshoot (in/rev)", &Breakdown::overshoot, 3);
  row("P_rot above its maximum, per layer (s)", &Breakdown::prot, 2);
  row("feed stalled, longest (s)", &Breakdown::stall, 1);
  row("penetration rate lost (%)", &Breakdown::rate, 2);
  row("settled feed swing (psi p-p)", &Breakdown::swing, 0);
  row("settled R/N off the preset (in/rev)", &Breakdown::settled, 4);
  std::vector<std::string> cost = {"cost"};
  for (const NamedEvaluation& set : sets) {
    cost.push_back(Fixed(set.evaluation->cost, 3));
    cost.push_back("");
  }
  table.AddRow(cost);
  out << "Cost breakdown over "
      << (one ? std::to_string(sets.front().evaluation->cases.size()) + " scenarios (mean; worst)"
              : std::string("each set (mean; worst)"))
      << '\n';
  table.Print(out);
  out << "Targets: settled swing < 50 psi, settled R/N within 0.02 in/rev where the rock allows, "
         "P_rot over its maximum <= 1 s, feed stalled <= 1 s, rate lost <= 5 % of what the "
         "constraints allow\n";
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::size_t n = sets[k].evaluation->cases.size();
    out << "  " << (one ? "" : sets[k].name + ": ") << "met in " << breakdowns[k].meeting << " of "
        << n << (one ? " scenarios (" : " runs (")
        << Fixed(100.0 * breakdowns[k].meeting / static_cast<double>(n), 1) << " %)";
    std::string by;
    for (const auto& [target, count] : breakdowns[k].missed_by) {
      by += (by.empty() ? "" : ", ") + target + " " + std::to_string(count);
    }
    out << (by.empty() ? "" : "; missed by " + by) << '\n';
  }
  // The runs of the controller tuned that missed, with why and on what plant (the thesis's
  // misses are counted above, not listed).
  for (const NamedEvaluation& set : sets) {
    if (set.name == "thesis") continue;
    for (std::size_t i = 0; i < set.evaluation->cases.size(); ++i) {
      const control::CaseCost& c = set.evaluation->cases[i];
      if (c.meets_targets) continue;
      std::string why;
      for (const control::Miss& m : control::MissedTargets(c)) {
        why += (why.empty() ? "" : ", ") + m.Text();
      }
      out << "  missed: " << c.scenario << " (" << why << ")";
      const std::string& plant = (*set.cases)[i].description;
      out << (plant.empty() ? "" : " on " + plant) << '\n';
    }
  }
}

std::string RangeText(const control::Range& r, int decimals) {
  return Fixed(r.low, decimals) + " to " + Fixed(r.high, decimals);
}

// The ranges an ensemble was drawn from, as the output states them.
std::string RangesText(const control::PerturbRanges& r) {
  std::string text = "K x" + RangeText(r.k_factor, 2) + ", x " + RangeText(r.x_shift, 2) + ", y " +
                     RangeText(r.y_shift, 2) + ", feed delay " + RangeText(r.feed_delay_s, 2) +
                     " s, feed tau " + RangeText(r.feed_tau_s, 2) + " s, rotary wn x" +
                     RangeText(r.rotary_wn_factor, 2);
  if (r.rotary_delay_s) text += ", rotary delay " + RangeText(*r.rotary_delay_s, 2) + " s";
  if (r.rpm) text += ", " + RangeText(*r.rpm, 0) + " rev/min";
  return text;
}

void RunTune(const TuneOptions& options) {
  const model::DrillModel model = ReadModelInFeedPressure(options.model_path, "tune");
  const sim::ControllerKind kind = options.kind == "thesis"     ? sim::ControllerKind::kThesis
                                   : options.kind == "adaptive" ? sim::ControllerKind::kAdaptive
                                                                : sim::ControllerKind::kScheduled;
  const bool ensemble = options.ensemble > 0;
  const control::PerturbRanges ranges =
      ensemble ? control::ParsePerturbRanges(options.perturb, "--perturb")
               : control::PerturbRanges{};
  const std::vector<std::string> files = ScenarioFiles(options.scenario_paths);
  std::vector<sim::Scenario> scenarios;
  for (const std::string& file : files) scenarios.push_back(sim::ReadScenarioForModel(file, model));
  if (!options.output_path.empty() && !options.template_path.empty()) {
    sim::ReadScenarioForModel(options.template_path, model);
  }
  const std::vector<control::TuneCase> tuning =
      ensemble
          ? control::DrawEnsemble(model, scenarios, ranges, options.seed, control::DrawSet::kTuning,
                                  static_cast<std::size_t>(options.ensemble))
          : control::CasesOnTheModel(model, scenarios);

  control::TuneSettings settings;
  settings.kind = kind;
  settings.threads = options.threads;
  settings.refine_evaluations = options.refine;
  const auto started = std::chrono::steady_clock::now();
  control::Evaluation best;
  int evaluations = 1;
  if (!options.gains.empty()) {
    best = control::Evaluator(model, tuning, kind, settings.weights, options.threads)(
        {options.gains[0], options.gains[1], options.gains[2]});
  } else {
    const control::TuneResult result =
        control::Tune(model, tuning, settings, [&](const control::Evaluation& e, int count) {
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

  // An ensemble tune reports on plants it never saw: the tuned controller and the thesis's,
  // with the first scenario's gains (section 8.2's in the shipped grid), side by side.
  std::vector<control::TuneCase> reporting;
  control::Evaluation reported;
  control::Evaluation thesis;
  const sim::LoopSettings& first_loop = scenarios.front().controller.rn_loop;
  const control::Gains thesis_gains{first_loop.kp, first_loop.ki, first_loop.kv};
  std::vector<NamedEvaluation> sets = {{ensemble ? "tuning" : "scenarios", &best, &tuning}};
  if (ensemble) {
    reporting =
        control::DrawEnsemble(model, scenarios, ranges, options.seed, control::DrawSet::kReporting,
                              static_cast<std::size_t>(options.holdout));
    reported =
        control::Evaluator(model, reporting, kind, settings.weights, options.threads)(best.gains);
    thesis = control::Evaluator(model, reporting, sim::ControllerKind::kThesis, settings.weights,
                                options.threads)(thesis_gains);
    sets.push_back({"reporting", &reported, &reporting});
    sets.push_back({"thesis", &thesis, &reporting});
  }

  OutputSet outputs;
  if (!options.report_path.empty()) {
    outputs.Write(options.report_path, [&](std::ostream& out) { WriteReport(sets, out); });
  }
  if (!options.output_path.empty()) {
    const std::string template_path =
        options.template_path.empty() ? files.front() : options.template_path;
    WriteScenarioFrom(
        template_path, options.output_path,
        {kind, best.gains, true,
         std::string("R/N gains of the ") + sim::ControllerKindName(kind) +
             " controller found by drillkit tune over " + std::to_string(tuning.size()) +
             (ensemble ? " plants" : " scenarios") + " (mean cost " + Fixed(best.cost, 3) +
             "), on " + std::filesystem::path(template_path).filename().string() + ".",
         std::nullopt},
        outputs);
  }
  if (!options.misses_dir.empty()) {
    WriteMisses(options.misses_dir, files, reporting, reported, kind, outputs);
  }
  outputs.Commit();

  // "1 plant", "2 plants".
  const auto count = [](long n, const std::string& noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
  };
  const auto n_tuning = static_cast<long>(tuning.size());
  std::cout << (options.gains.empty() ? "Tuned" : "Evaluated") << " the "
            << sim::ControllerKindName(kind) << " controller on "
            << (ensemble ? count(n_tuning, "plant") + " drawn around the model"
                         : count(n_tuning, "scenario"))
            << ": " << count(evaluations, "evaluation") << ", "
            << count(evaluations * n_tuning, "simulation") << " in " << Fixed(seconds, 1)
            << " s on " << count(options.threads, "thread") << "\n";
  if (ensemble) {
    std::cout << "Ensemble (seed " << options.seed << "): " << RangesText(ranges) << "; "
              << count(static_cast<long>(scenarios.size()), "scenario")
              << " in turn. Tuning set: " << count(n_tuning, "plant")
              << " (in-sample); reporting set: " << reporting.size()
              << " other plants the tuning never saw (out-of-sample); thesis: the thesis kind "
                 "with gains kp "
              << Fixed(thesis_gains.kp, 1) << ", ki " << Fixed(thesis_gains.ki, 1) << ", kv "
              << Fixed(thesis_gains.kv, 1) << " on the reporting set\n";
  }
  std::cout << "R/N gains: kp " << Fixed(best.gains.kp, 1) << ", ki " << Fixed(best.gains.ki, 1)
            << ", kv " << Fixed(best.gains.kv, 1) << "\n";
  const WorstMargins margins = MarginsOver(model, scenarios, kind, best.gains);
  std::cout << "Smallest margins" << (ensemble ? " on the model" : "") << ": gain "
            << Fixed(margins.gain_margin_db, 1) << " dB (" << margins.gain_margin_at << "), phase "
            << Fixed(margins.phase_margin_deg, 1) << " deg (" << margins.phase_margin_at << ")\n";
  PrintBreakdowns(sets, std::cout);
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
  CLI::Option* ensemble =
      tune->add_option("--ensemble", options->ensemble,
                       "Tune on N plants drawn around the model (docs/control.md, Robustness)")
          ->check(CLI::Range(1, 100000));
  tune->add_option("--holdout", options->holdout,
                   "With --ensemble: report on M other plants (default 200)")
      ->check(CLI::Range(1, 100000))
      ->needs(ensemble);
  tune->add_option("--perturb", options->perturb,
                   "With --ensemble: the ranges, e.g. K=0.3:3,x=0.15,y=0.15,feed_delay_s=0.1:0.4,"
                   "feed_tau_s=0.15:0.6,rotary_wn=0.3,rpm=20:130 (default: these without rpm)")
      ->needs(ensemble);
  tune->add_option("--seed", options->seed, "With --ensemble: the draws' seed (default 1)")
      ->needs(ensemble);
  tune->add_option("--write-misses", options->misses_dir,
                   "With --ensemble: write each reporting run that missed a target here, as "
                   "PLANT.plant.json and PLANT.scenario.json for simulate --plant")
      ->needs(ensemble);
  tune->callback([options] { RunTune(*options); });
}

}  // namespace drillkit::cli
