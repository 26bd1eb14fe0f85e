#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "acquisition/channel_map.h"
#include "cli/commands.h"
#include "cli/law_units.h"
#include "cli/plot.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "identification/actuator_fit.h"
#include "model/model_file.h"
#include "pipeline/report_data.h"
#include "regression/rock_fits.h"

namespace drillkit::cli {
namespace {

struct ReportOptions {
  std::string model_path;
  std::string observations_path;
  std::vector<std::string> validation_paths;
  std::string actuator_log;
  std::string output_path;
  UnitSystem units = UnitSystem::kDrillkit;  // of the figures' axes
};

std::string Html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table><tr>";
  for (const auto& h : header) out += "<th>" + Html(h) + "</th>";
  out += "</tr>";
  for (const auto& row : rows) {
    out += "<tr>";
    for (const auto& cell : row) out += "<td>" + Html(cell) + "</td>";
    out += "</tr>";
  }
  return out + "</table>\n";
}

// An estimate with its 95 % interval, "-" where there is none.
std::string Interval(const std::optional<fitting::Estimate>& e) {
  if (!e) return "-";
  return Significant(e->value, 4) + " [" + Significant(e->low95, 4) + ", " +
         Significant(e->high95, 4) + "]";
}

// A gnuplot script's head: the SVG terminal and a title.
std::string Head(const std::string& title, const std::string& x, const std::string& y) {
  return "set terminal svg size 560,380 dynamic font 'Sans,11'\nset grid\nset key left top "
         "noenhanced\n"
         "set title '" +
         title + "' noenhanced\nset xlabel '" + x + "' noenhanced\nset ylabel '" + y +
         "' noenhanced\n";
}

std::string Figure(const std::string& svg, const std::string& caption) {
  return "<figure>" + svg + "<figcaption>" + Html(caption) + "</figcaption></figure>\n";
}

// The five figures of chapter 5 for one rock (figures 5.4-5.14), their axes in `u`'s units:
// the points scaled by its factors, the fitted curves' coefficients converted as LawUnits
// says.
std::string RockFigures(const regression::RockFits& r,
                        const regression::ObservationTable& t,
                        double longest_insert_in,
                        const LawUnits& u) {
  std::set<std::size_t> discarded;
  for (const auto* f : {&r.rate, &r.disturbance})
    for (const auto& d : f->discarded) discarded.insert(d.row);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (t.rows[i].rock == r.rock) rows.push_back(i);
  std::string html;
  const std::optional<regression::PowerLawEstimates> law = r.PowerLaw();
  const bool rate = law && law->y;
  const double ln_k = rate ? law->ln_k.value : 0.0;
  const double x = rate ? law->x.value : 0.0, y = rate ? law->y->value : 0.0;
  // R against W in groups of constant N, and against N in groups of constant W (within
  // 10 %, as the thesis grouped them: figures 5.4-5.6).
  for (const bool against_w : {true, false}) {
    std::map<long, std::vector<std::pair<double, double>>> groups;
    std::vector<std::pair<double, double>> out;
    for (const std::size_t i : rows) {
      const auto& o = t.rows[i];
      const double held = against_w ? o.rpm : u.c_w * o.w;
      const double x_value = against_w ? u.c_w * o.w : o.rpm;
      const double r_value = u.c_r * o.rate_ft_per_hr;
      if (!std::isfinite(r_value) || !std::isfinite(x_value)) continue;
      if (discarded.count(i)) {
        out.emplace_back(x_value, r_value);
      } else {
        groups[std::lround(std::log(held) / std::log(1.2))].emplace_back(x_value, r_value);
      }
    }
    std::string script = Head(r.rock + (against_w ? ": R against W" : ": R against N"),
                              against_w ? "W (" + u.w + ")" : "N (rev/min)", "R (" + u.r + ")");
    std::string plot = "plot ";
    int k = 0;
    std::vector<std::pair<double, double>> others;  // states in groups of fewer than 3
    for (const auto& [key, points] : groups) {
      if (points.size() < 3) {
        others.insert(others.end(), points.begin(), points.end());
        continue;
      }
      const double held = std::pow(1.2, static_cast<double>(key));
      script += DataBlock("g" + std::to_string(k), points);
      plot += std::string(k ? ", " : "") + "$g" + std::to_string(k) + " with points pt 7 lc " +
              std::to_string(k + 1) + " title '" + (against_w ? "N ~ " : "W ~ ") +
              Significant(held, 3) + (against_w ? " rev/min" : " " + u.w) + "'";
      if (rate) {
        // R_u = c_R K (W_u / c_W)^x N^y, at the group's N or W.
        const double c =
            u.c_r * std::exp(ln_k) * std::pow(u.c_w, -x) * std::pow(held, against_w ? y : x);
        plot += ", " + Significant(c, 8) + " * x**" + Significant(against_w ? x : y, 8) +
                " with lines lc " + std::to_string(k + 1) + " notitle";
      }
      ++k;
    }
    if (!others.empty()) {
      script += DataBlock("o", others);
      plot +=
          std::string(k ? ", " : "") + "$o with points pt 6 lc rgb '#999999' title 'other states'";
      ++k;
    }
    if (!out.empty()) {
      script += DataBlock("out", out);
      plot += std::string(k ? ", " : "") +
              "$out with points pt 2 ps 1.5 lc rgb 'black' title 'discarded'";
    }
    if (k == 0 && out.empty()) continue;
    html += Figure(GnuplotSvg(script + plot + "\n"),
                   against_w ? "R against W at constant N with the fitted law (figures 5.4-5.6)"
                             : "R against N at constant W with the fitted law");
  }
  // R/N against W with the longest insert (figures 5.7-5.9); P_dist / W against
  // sqrt(R/N) with Warren's line (5.10-5.11); P_dist against W with a W^b (5.12-5.14).
  std::vector<std::pair<double, double>> rn, warren, dist, rn_out, warren_out, dist_out;
  for (const std::size_t i : rows) {
    const auto& o = t.rows[i];
    const bool gone = discarded.count(i) > 0;
    const double w = u.c_w * o.w, rn_value = u.c_rn * o.rn_in_per_rev, p = u.c_p * o.dist;
    if (std::isfinite(rn_value)) (gone ? rn_out : rn).emplace_back(w, rn_value);
    if (std::isfinite(p) && w > 0 && std::isfinite(rn_value) && rn_value >= 0) {
      (gone ? warren_out : warren).emplace_back(std::sqrt(rn_value), p / w);
      (gone ? dist_out : dist).emplace_back(w, p);
    }
  }
  const auto scatter = [&](const std::string& title, const std::string& xl, const std::string& yl,
                           const std::vector<std::pair<double, double>>& kept,
                           const std::vector<std::pair<double, double>>& gone,
                           const std::string& curve, const std::string& curve_title,
                           const std::string& caption) {
    if (kept.empty() && gone.empty()) return;
    std::string script = Head(r.rock + ": " + title, xl, yl) + DataBlock("k", kept);
    std::string plot = "plot $k with points pt 7 lc rgb '#1f4e9a' title 'observations'";
    if (!gone.empty()) {
      script += DataBlock("g", gone);
      plot += ", $g with points pt 2 ps 1.5 lc rgb 'black' title 'discarded'";
    }
    if (!curve.empty())
      plot += ", " + curve + " with lines lw 2 lc rgb '#a0301e' title '" + curve_title + "'";
    html += Figure(GnuplotSvg(script + plot + "\n"), caption);
  };
  const std::string w_axis = "W (" + u.w + ")";
  scatter("R/N against W", w_axis, "R/N (" + u.rn + ")", rn, rn_out,
          Significant(u.c_rn * longest_insert_in, 6), "longest insert",
          "R/N against W with the longest insert (figures 5.7-5.9)");
  scatter("P_dist / W against sqrt(R/N)", "sqrt(R/N) (sqrt(" + u.rn + "))",
          "P_dist / W (" + u.p + " per " + u.w + ")", warren, warren_out,
          r.Warren()
              ? Significant(r.Warren()->k1.value * u.c_p / u.c_w, 8) + " + " +
                    Significant(r.Warren()->k2.value * u.c_p / (u.c_w * std::sqrt(u.c_rn)), 8) +
                    " * x"
              : "",
          "K1 + K2 sqrt(R/N)", "Warren's torque model (figures 5.10-5.11)");
  scatter("P_dist against W", w_axis, "P_dist (" + u.p + ")", dist, dist_out,
          r.Disturbance() ? Significant(u.c_p * std::exp(r.Disturbance()->ln_a.value) *
                                            std::pow(u.c_w, -r.Disturbance()->b.value),
                                        8) +
                                " * x**" + Significant(r.Disturbance()->b.value, 8)
                          : "",
          "a W^b", "P_dist against W with the fitted law (figures 5.12-5.14)");
  return html;
}

std::string ActuatorSection(const pipeline::ActuatorReportData& a) {
  std::string html = "<h2>Actuators (section 6.2)</h2>\n<p>From " + Html(a.log) + ". " +
                     Html(a.filters) + ".</p>\n";
  std::vector<std::vector<std::string>> rows;
  std::vector<std::pair<std::string, identification::ActuatorFit>> fits;
  for (const pipeline::ReportedActuator& r : a.actuators) {
    if (r.fit) {
      fits.emplace_back(r.name, *r.fit);
    } else {
      html += "<p>" + std::string(r.name == "rotary" ? "Rotary" : "Feed") +
              " actuator not fitted: " + Html(r.not_fitted) + "</p>\n";
    }
  }
  for (const auto& [name, f] : fits) {
    std::string params;
    for (const auto& p : f.parameters)
      params += (params.empty() ? "" : ", ") + p.name + " " + Significant(p.value, 4) + " ± " +
                Significant(p.se, 2);
    rows.push_back({name, f.model, params, Fixed(f.fit_percent, 1), std::to_string(f.steps)});
  }
  html += Table({"actuator", "model", "parameters (± one standard error)", "fit %", "steps"}, rows);
  for (const auto& [name, f] : fits) {
    if (f.responses.empty()) continue;
    const auto& r = f.responses.front();
    std::vector<std::pair<double, double>> sp, measured, fitted;
    for (std::size_t k = 0; k < r.time_s.size(); ++k) {
      sp.emplace_back(r.time_s[k], r.setpoint[k]);
      measured.emplace_back(r.time_s[k], r.measured[k]);
      fitted.emplace_back(r.time_s[k], r.fitted[k]);
    }
    const std::string script =
        Head(name + " actuator: first step", "t (s)",
             name == "rotary" ? "N (rev/min)" : "W (psi)") +
        DataBlock("s", sp) + DataBlock("m", measured) + DataBlock("f", fitted) +
        "plot $s with lines dt 2 lc rgb '#777777' title 'set-point', $m with lines lc rgb "
        "'#1f4e9a' title 'measured', $f with lines lw 2 lc rgb '#a0301e' title 'fitted'\n";
    html +=
        Figure(GnuplotSvg(script), name + " actuator step, measured against fitted (figure 6.2)");
  }
  return html;
}

std::string ValidationSection(const std::string& path) {
  return Figure(ValidationOverlaySvg(path, std::filesystem::path(path).filename().string()),
                "The log against the simulated plant (figures 8.1-8.2)");
}

void RunReport(const ReportOptions& o) {
  const pipeline::ReportData data =
      pipeline::GatherReportData(o.model_path, o.observations_path, o.actuator_log);
  const model::DrillModel& model = data.model;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>drillkit report</title>\n"
          "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;color:#222}"
          "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
          "font-size:0.9em}th{background:#eee}figure{display:inline-block;margin:0.5em;width:560px}"
          "figure svg{width:100%;height:auto}figcaption{font-size:0.85em;color:#555}</style>"
          "</head><body>\n<h1>drillkit report</h1>\n<p>Model "
       << Html(o.model_path) << ", written by drillkit " << kVersion << ".</p>\n";
  // The laws, from a re-fit of the observations when given (intervals, discards, forms),
  // else as the model file holds them.
  std::vector<std::vector<std::string>> rate, dist, warren, forms;
  const regression::SteadyStateFits& fits = data.fits;
  const regression::ObservationTable table = data.table.value_or(regression::ObservationTable{});
  if (data.table) {
    for (const auto& r : fits.rocks) {
      const auto law = r.PowerLaw();
      const auto disturbance = r.Disturbance();
      const auto warren_law = r.Warren();
      rate.push_back({r.rock, law ? Significant(std::exp(law->ln_k.value), 4) : r.rate.skipped,
                      law ? Interval(law->x) : "-", law ? Interval(law->y) : "-",
                      Fixed(r.rate.r2, 3), Fixed(100.0 * r.rate.discarded_fraction, 2),
                      r.best_form});
      dist.push_back(
          {r.rock,
           disturbance ? Significant(std::exp(disturbance->ln_a.value), 4) : r.disturbance.skipped,
           disturbance ? Interval(disturbance->b) : "-", Fixed(r.disturbance.r2, 3),
           Fixed(100.0 * r.disturbance.discarded_fraction, 2)});
      warren.push_back(
          {r.rock, warren_law ? Interval(warren_law->k1) : "-",
           warren_law ? Interval(warren_law->k2) : "-",
           r.warren_torque.ok() ? Fixed(r.warren_torque.r2, 3) : r.warren_torque.skipped});
      for (const auto* f : {&r.rate_linear}) {
        if (!f->form.empty()) forms.push_back({r.rock, f->form, Fixed(f->r2, 4), Fixed(f->aic, 1)});
      }
      for (const auto& a : r.alternatives)
        forms.push_back(
            {r.rock, a.form, a.ok() ? Fixed(a.r2, 4) : "-", a.ok() ? Fixed(a.aic, 1) : a.skipped});
    }
  } else {
    for (const auto& [id, rock] : model.rocks) {
      const auto& p = rock.penetration_rate;
      rate.push_back({id, Significant(p.K, 4), Significant(p.x, 4), Significant(p.y, 4),
                      p.fit.r2 ? Fixed(*p.fit.r2, 3) : "-",
                      p.fit.discarded_fraction ? Fixed(100 * *p.fit.discarded_fraction, 2) : "-",
                      "-"});
      if (const auto& d = rock.disturbance_pressure) {
        dist.push_back(
            {id, Significant(d->a, 4), Significant(d->b, 4), d->fit.r2 ? Fixed(*d->fit.r2, 3) : "-",
             d->fit.discarded_fraction ? Fixed(100 * *d->fit.discarded_fraction, 2) : "-"});
      } else {
        dist.push_back({id, "not fitted (rate_only)", "-", "-", "-"});
      }
      if (rock.warren)
        warren.push_back(
            {id, Significant(rock.warren->K1, 4), Significant(rock.warren->K2, 4), "-"});
    }
  }
  // The tables hold the model's (or the re-fit's) coefficients in drillkit's units.
  const std::string w_unit = model.w_quantity == model::WQuantity::kWeightOnBit ? "klbf" : "psi";
  html << "<h2>Penetration rate, R = K W^x N^y (like table 5.1; R ft/hr, W " << w_unit
       << ", N rev/min; 95 % intervals)</h2>\n"
       << Table({"rock", "K", "x", "y", "R^2", "% discarded", "best chapter 3 form"}, rate)
       << "<h2>Disturbance pressure, P_dist = a W^b (like table 5.4; P_dist psi, W " << w_unit
       << ")</h2>\n"
       << Table({"rock", "a", "b", "R^2", "% discarded"}, dist)
       << "<h2>Warren's torque model, P_dist = [K1 + K2 sqrt(R/N)] W (like table 5.3; P_dist psi, "
          "W "
       << w_unit << ", R/N in/rev)</h2>\n"
       << Table({"rock", "K1", "K2", "R^2"}, warren);
  if (!forms.empty()) {
    html << "<h2>Penetration-rate forms in R space (chapter 3)</h2>\n"
         << Table({"rock", "form", "R^2", "AIC"}, forms);
  }
  for (const auto& r : fits.rocks) {
    html << "<h2>"
         << Html(model::DisplayName(
                r.rock, model.rocks.count(r.rock) ? model.rocks.at(r.rock) : model::Rock{}))
         << "</h2>\n"
         << RockFigures(r, table, model.rig.longest_insert_in, LawUnits(o.units, table.quantities));
    std::vector<std::vector<std::string>> gone;
    for (const auto* f : {&r.rate, &r.disturbance})
      for (const auto& d : f->discarded)
        gone.push_back({table.logs[d.row], Fixed(table.rows[d.row].depth_ft, 2),
                        f == &r.rate ? "R" : "P_dist", d.reason});
    if (!gone.empty()) html << Table({"log", "depth (ft)", "fit", "discarded because"}, gone);
  }
  if (data.actuators) html << ActuatorSection(*data.actuators);
  if (!o.validation_paths.empty()) {
    html << "<h2>Validation (section 8.1)</h2>\n";
    for (const auto& v : o.validation_paths) html << ValidationSection(v);
  }
  const auto& p = model.provenance;
  std::vector<std::vector<std::string>> inputs;
  for (const auto& i : p.inputs) inputs.push_back({i});
  html << "<h2>Provenance</h2>\n<p>" << Html(p.source) << ", " << Html(p.created) << ", drillkit "
       << Html(p.drillkit_version) << ". " << Html(p.notes) << "</p>\n"
       << Table({"inputs"}, inputs) << "</body></html>\n";
  WriteFileAtomically(o.output_path, [&](std::ostream& out) { out << html.str(); });
  std::cout << "Wrote " << o.output_path << "\n";
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* report = app.add_subcommand(
      "report", "One self-contained HTML report: the fits' tables and the thesis's figures");
  report->add_option("--model", o->model_path, "The model")->required();
  report->add_option("--observations", o->observations_path,
                     "Observations to re-fit for intervals, discards and the figures of chapter 5");
  report->add_option("--validation", o->validation_paths,
                     "drillkit validate series (LOG.validation.csv), repeatable");
  report->add_option("--actuator-log", o->actuator_log,
                     "A 1 kHz log with step tests, for the actuator fits (section 6.2)");
  report->add_option("-o,--output", o->output_path, "HTML file to write")->required();
  AddUnitsOption(*report, o->units);
  report->callback([o] { RunReport(*o); });
}

}  // namespace drillkit::cli
