#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/law_units.h"
#include "cli/table.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/output_set.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "model/strata.h"
#include "pipeline/actuators.h"
#include "pipeline/fitted_model.h"
#include "pipeline/observe_logs.h"
#include "regression/rock_fits.h"

namespace drillkit::cli {
namespace {

struct FitOptions {
  std::vector<std::string> logs;
  std::string map_path;
  std::string strata_path;
  std::string observations_path;
  std::string columns_path;
  std::string base_path;
  std::string output_path;
  std::string discards_path;
  bool smearing = false;
  bool discard_buried_inserts = false;
  double outlier_sigma = 3.0;
  int threads = 1;  // the fits' (every core unless told)
  pipeline::ObservingSettings observing;
  UnitSystem units = UnitSystem::kDrillkit;  // of the printed tables and the --discards CSV
};

// An estimate times `scale` (a unit's) with its standard error, "-" where there is none.
std::string Shown(const std::optional<fitting::Estimate>& e, double scale = 1.0) {
  if (!e) return "-";
  return Significant(scale * e->value, 4) + " +- " + Significant(std::abs(scale) * e->se, 2);
}

// Where an observation came from, as a user finds it again: its log, its row in the table,
// and its depth or time where known (never "nan").
std::string WhereIs(const regression::ObservationTable& table,
                    std::size_t row,
                    const LawUnits& units) {
  const regression::Observation& o = table.rows[row];
  std::string where = table.logs[row] + " row " + std::to_string(row + 1);
  if (std::isfinite(o.depth_ft)) {
    where += " at " + Fixed(units.c_depth * o.depth_ft, 2) + " " + units.depth;
  }
  if (std::isfinite(o.state.start_s)) {
    where += ", " + Fixed(o.state.start_s, 1) + " to " + Fixed(o.state.end_s, 1) + " s";
  }
  return where;
}

// --discards FILE: every discarded observation of every fit, one a row.
void WriteDiscards(const regression::SteadyStateFits& fits,
                   const regression::ObservationTable& table,
                   std::ostream& out) {
  out << "rock,fit,row,log,depth_ft,start_s,end_s,kind,reason\n";
  const auto number = [](double v) { return std::isfinite(v) ? Significant(v, 8) : ""; };
  for (const auto& r : fits.rocks) {
    for (const auto* f : {&r.rate, &r.disturbance, &r.warren_torque}) {
      for (const auto& d : f->discarded) {
        const regression::Observation& o = table.rows[d.row];
        WriteCsvRecord(
            out, {r.rock, f->form, std::to_string(d.row + 1), table.logs[d.row], number(o.depth_ft),
                  number(o.state.start_s), number(o.state.end_s), d.Kind(), d.reason});
      }
    }
  }
}

void PrintTables(const regression::SteadyStateFits& fits,
                 const regression::ObservationTable& table,
                 bool smearing,
                 const LawUnits& u) {
  const std::string& w = u.w;
  std::cout << "\nPenetration rate, R = K W^x N^y (eqs 5.2-5.5; like table 5.1; R " << u.r << ", W "
            << w << ", N rev/min; +- one standard error)\n";
  // max h: the largest leverage (hat value) of one observation in the fit; p / n on average.
  TextTable rate({"rock", "K", "x", "y", "R^2", "used", "% discarded", "smearing", "max h"});
  for (const auto& r : fits.rocks) {
    if (!r.rate.ok()) {
      rate.AddRow({r.rock, "skipped: " + r.rate.skipped, "", "", "", "", "", "", ""});
      continue;
    }
    const regression::PowerLawEstimates law = *r.PowerLaw();
    const double k = u.c_r * regression::RateK(r.rate, smearing) * std::pow(u.c_w, -law.x.value);
    rate.AddRow({r.rock, Significant(k, 4), Shown(law.x), Shown(law.y), Fixed(r.rate.r2, 3),
                 std::to_string(r.rate.observations), Fixed(100.0 * r.rate.discarded_fraction, 2),
                 Fixed(r.rate.smearing, 4), Fixed(r.rate.max_leverage, 2)});
  }
  rate.Print(std::cout);
  std::cout << "\nPenetration-rate forms compared in R space (chapter 3), by R^2 and AIC\n";
  TextTable forms({"rock", "form", "R^2", "AIC", ""});
  for (const auto& r : fits.rocks) {
    std::vector<const regression::LawFit*> all = {&r.rate_linear};
    for (const auto& a : r.alternatives) all.push_back(&a);
    for (const regression::LawFit* f : all) {
      if (f->form.empty()) continue;
      forms.AddRow({r.rock, f->form, f->ok() ? Fixed(f->r2, 4) : "skipped",
                    f->ok() ? Fixed(f->aic, 1) : f->skipped, f->form == r.best_form ? "best" : ""});
    }
  }
  forms.Print(std::cout);
  std::cout << "\nDisturbance pressure, P_dist = a W^b (like table 5.4; P_dist " << u.p << ", W "
            << w << ")\n";
  TextTable dist({"rock", "a", "b", "R^2", "used", "% discarded"});
  for (const auto& r : fits.rocks) {
    if (!r.disturbance.ok()) {
      dist.AddRow({r.rock, "skipped: " + r.disturbance.skipped, "", "", "", ""});
      continue;
    }
    const regression::DisturbanceEstimates law = *r.Disturbance();
    const double a = u.c_p * std::exp(law.ln_a.value) * std::pow(u.c_w, -law.b.value);
    dist.AddRow({r.rock, Significant(a, 4), Shown(law.b), Fixed(r.disturbance.r2, 3),
                 std::to_string(r.disturbance.observations),
                 Fixed(100.0 * r.disturbance.discarded_fraction, 2)});
  }
  dist.Print(std::cout);
  std::cout << "\nWarren's torque model, P_dist = [K1 + K2 sqrt(R/N)] W (eq 5.7; like table 5.3; "
               "P_dist "
            << u.p << ", W " << w << ", R/N " << u.rn << ")\n";
  TextTable warren({"rock", "K1", "K2", "R^2"});
  for (const auto& r : fits.rocks) {
    if (!r.warren_torque.ok()) {
      warren.AddRow({r.rock, "skipped: " + r.warren_torque.skipped, "", ""});
      continue;
    }
    const regression::WarrenEstimates law = *r.Warren();
    warren.AddRow({r.rock, Shown(law.k1, u.c_p / u.c_w),
                   Shown(law.k2, u.c_p / (u.c_w * std::sqrt(u.c_rn))),
                   Fixed(r.warren_torque.r2, 3)});
  }
  warren.Print(std::cout);
  if (fits.droop.ok()) {
    std::cout << "\nRotary droop (eq 6.3): N = N_no_load - " << Shown(fits.DroopK(), 1.0 / u.c_p)
              << " P_rot (rev/min, P_rot " << u.p << "), from " << fits.droop.observations
              << " states with the rotary set-point\n";
  } else {
    std::cout << "\nRotary droop (eq 6.3): not fitted (" << fits.droop.skipped << ")\n";
  }
  const auto section = [](bool& opened, const char* title) {
    if (!opened) std::cout << "\n" << title << "\n";
    opened = true;
  };
  bool discards = false, notes = false;
  for (const auto& r : fits.rocks) {
    for (const auto* f : {&r.rate, &r.disturbance}) {
      if (f->discarded.empty()) continue;
      section(discards,
              "Discarded observations, counted by reason (the first three listed; every "
              "one with --discards FILE)");
      std::map<std::string, int> by_kind;
      for (const auto& d : f->discarded) ++by_kind[d.Kind()];
      std::string counts;
      for (const auto& [kind, n] : by_kind) {
        counts += (counts.empty() ? "" : ", ") + kind + " " + std::to_string(n);
      }
      std::cout << "  " << r.rock << ", " << (f == &r.rate ? "R" : "P_dist") << " fit: " << counts
                << "\n";
      for (std::size_t k = 0; k < f->discarded.size() && k < 3; ++k) {
        const auto& d = f->discarded[k];
        std::cout << "    " << WhereIs(table, d.row, u) << ": " << d.reason << "\n";
      }
      if (f->discarded.size() > 3) {
        std::cout << "    and " << f->discarded.size() - 3 << " more\n";
      }
    }
  }
  for (const auto& r : fits.rocks) {
    std::vector<const regression::LawFit*> laws = {&r.rate, &r.rate_linear};
    for (const auto& a : r.alternatives) laws.push_back(&a);
    laws.push_back(&r.disturbance);
    for (const auto* f : laws) {
      for (const std::string& note : f->notes) {
        section(notes, "Notes");
        std::cout << "  " << r.rock << ": " << note << "\n";
      }
    }
  }
}

void PrintActuators(const pipeline::IdentifiedActuators& a) {
  if (!a.rotary && !a.feed) return;
  std::cout << "\nActuators from step tests (section 6.2; +- one standard error)\n";
  TextTable t({"actuator", "model", "parameters", "fit %", "lag-1 r", "steps"});
  for (const auto* f : {&a.rotary, &a.feed}) {
    if (!*f) continue;
    std::string params;
    for (const auto& p : (*f)->parameters)
      params += (params.empty() ? "" : ", ") + p.name + " " + Significant(p.value, 4) + " +- " +
                Significant(p.se, 2);
    t.AddRow({f == &a.rotary ? "rotary" : "feed", (*f)->model, params, Fixed((*f)->fit_percent, 1),
              std::isfinite((*f)->residual_lag1) ? Fixed((*f)->residual_lag1, 2) : "-",
              std::to_string((*f)->steps)});
  }
  t.Print(std::cout);
  for (const auto* f : {&a.rotary, &a.feed}) {
    if (*f) {
      for (const std::string& note : (*f)->notes) std::cout << "  " << note << "\n";
    }
  }
}

void RunFit(const FitOptions& o) {
  if (o.logs.empty() == o.observations_path.empty()) {
    throw InputError("fit", "options", "expected logs or --observations FILE, one of the two");
  }
  if (!o.logs.empty() && o.strata_path.empty()) {
    throw InputError("fit", "options", "expected --strata S with logs");
  }
  if (!o.output_path.empty() && o.base_path.empty()) {
    throw InputError("fit", "--base",
                     "expected a base model to write " + o.output_path +
                         ": the logs cannot determine the rig facts and actuators");
  }
  const std::optional<model::DrillModel> base =
      o.base_path.empty() ? std::nullopt : std::optional(model::ReadModelFile(o.base_path));
  pipeline::ObservedLogs observed;
  std::set<std::string> strata_rocks;  // with logs: every rock the strata name
  if (!o.logs.empty()) {
    const model::Strata strata = model::ReadStrataFile(o.strata_path);
    std::optional<pipeline::KnownFriction> fallback;
    if (base) fallback = pipeline::KnownFriction{base->rotation_friction, o.base_path};
    observed = pipeline::ObserveLogs({o.logs, o.map_path, o.observing, {}, fallback, true}, strata);
    PrintMessages(observed.messages);
    for (const model::Layer& layer : strata.layers()) strata_rocks.insert(layer.rock_id);
  } else {
    observed.table =
        o.columns_path.empty()
            ? regression::ReadObservationsCsv(o.observations_path)
            : regression::ReadObservationsCsv(o.observations_path,
                                              regression::ReadObservationColumnMap(o.columns_path));
    std::cout << DisplayPath(o.observations_path) << ": " << observed.table.rows.size()
              << " observations\n";
  }
  regression::FitSettings settings;
  settings.outlier_sigma = o.outlier_sigma;
  settings.discard_buried_inserts = o.discard_buried_inserts;
  if (base) settings.longest_insert_in = base->rig.longest_insert_in;
  const regression::SteadyStateFits fits =
      regression::FitSteadyState(observed.table, settings, o.threads);
  PrintTables(fits, observed.table, o.smearing, LawUnits(o.units, observed.table.quantities));
  // The discards and the model appear together, or neither.
  OutputSet outputs;
  if (!o.discards_path.empty()) {
    outputs.Write(o.discards_path, [&](std::ostream& out) {
      WriteCsvIn(o.units, out,
                 [&](std::ostream& csv) { WriteDiscards(fits, observed.table, csv); });
    });
  }
  const pipeline::IdentifiedActuators actuators = pipeline::IdentifyActuators(
      observed.dynamics, base ? base->feed_actuator.delay_s : std::nan(""));
  PrintMessages(actuators.messages);
  PrintActuators(actuators);

  int made = (fits.droop.ok() ? 1 : 0) + (actuators.rotary ? 1 : 0) + (actuators.feed ? 1 : 0);
  int skipped = 0;
  for (const auto& r : fits.rocks) {
    for (const auto* f : {&r.rate, &r.disturbance, &r.warren_torque}) (f->ok() ? made : skipped)++;
  }
  if (made == 0) throw NoResultError("no fit could be made from the observations");
  if (skipped > 0) {
    std::cerr << "drillkit: warning: " << skipped << " fits skipped (the tables say why)\n";
  }
  if (o.output_path.empty()) {
    outputs.Commit();
    return;
  }
  pipeline::ModelBuildSettings build{o.smearing,  o.outlier_sigma, o.discard_buried_inserts,
                                     o.base_path, o.logs,          o.output_path,
                                     strata_rocks};
  for (const std::string* p : {&o.observations_path, &o.columns_path, &o.strata_path, &o.base_path})
    if (!p->empty()) build.inputs.push_back(*p);
  const pipeline::FittedModel fitted =
      pipeline::BuildModel(*base, fits, observed, actuators, build);
  const model::DrillModel& m = fitted.model;
  const nlohmann::json document = model::ModelToJson(m);
  outputs.Write(o.output_path, [&](std::ostream& out) { out << document.dump(2) << '\n'; });
  outputs.Commit();
  std::cout << "\nWrote " << DisplayPath(o.output_path) << " with " << m.rocks.size()
            << " rocks; from the base model: " << Joined(fitted.from_base, ", ") << "\n";
  if (!fitted.rate_only.empty()) {
    std::cout << "Written with the penetration-rate law alone (rate_only; simulate, validate, "
                 "margins and tune refuse them): "
              << Joined(fitted.rate_only, "; ") << "\n";
  }
  if (m.w_quantity == model::WQuantity::kWeightOnBit && !m.rig.hydraulics) {
    std::cout << "Its W is weight on bit and it has no rig.hydraulics (feed_area_in2, "
                 "torque_ft_lbf_per_psi; give them in the channel map's rig): simulate, "
                 "validate, margins and tune refuse it until it has\n";
  }
  if (!fitted.not_written.empty()) {
    throw NoResultError(o.output_path + " holds " + std::to_string(m.rocks.size()) +
                        " rocks; not written: " + Joined(fitted.not_written, "; "));
  }
}

}  // namespace

void AddFitCommand(CLI::App& app) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* fit = app.add_subcommand(
      "fit", "Fit the bit-rock laws of chapter 5 from test logs or an observation table");
  fit->add_option("LOG", o->logs, "Test logs (recordings, exports, depth-indexed logs)");
  fit->add_option("--channels", o->map_path, "Channel map for every LOG; default each sidecar");
  fit->add_option("--strata", o->strata_path, "Strata file giving the rock by depth (with LOGs)");
  AddObservingOptions(*fit, o->observing);
  fit->add_option("--observations", o->observations_path,
                  "An observation table instead of logs (drillkit observe's, or your own)");
  fit->add_option("--columns", o->columns_path,
                  "drillkit.observation-columns/1 map for your own table's columns");
  fit->add_option("--base", o->base_path,
                  "Model giving what the logs do not determine (rig, actuators, ...)");
  fit->add_option("-o,--output", o->output_path, "Model file to write (needs --base)");
  fit->add_option("--discards", o->discards_path,
                  "Write every discarded observation with its row, depth or time and reason (CSV)");
  AddUnitsOption(*fit, o->units);
  fit->add_flag("--smearing", o->smearing,
                "Apply Duan's smearing factor to K (mean, not median, R)");
  fit->add_flag("--discard-buried-inserts", o->discard_buried_inserts,
                "Discard observations with R/N above the longest insert (section 5.4)");
  fit->add_option("--outlier-sigma", o->outlier_sigma,
                  "Robust sigmas from the Huber fit beyond which an observation is an outlier")
      ->capture_default_str()
      ->check(Positive());
  o->threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  fit->add_option("--threads", o->threads,
                  "Threads for the fits (the rocks, and each rock's laws, side by side; the same "
                  "fits on any number); default every core")
      ->check(Positive());
  fit->callback([o] { RunFit(*o); });
}

}  // namespace drillkit::cli
