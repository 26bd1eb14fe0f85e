#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "model/model_file.h"
#include "model/strata.h"
#include "regression/segmentation.h"

namespace drillkit::cli {
namespace {

struct ObserveOptions {
  std::vector<std::string> logs;
  std::string map_path;
  std::string strata_path;
  std::string model_path;
  std::string output_path;
};

struct LogObservations {
  std::string log;
  std::vector<regression::Observation> observations;
};

void WriteObservationsCsv(const std::vector<LogObservations>& all, std::ostream& out) {
  out << "log,state,test,stepped,start_s,end_s,depth_ft,rock,feed_psi,feed_sd_psi,rpm,rpm_sd,rot_"
         "psi,"
         "rot_sd_psi,dist_psi,dist_sd_psi,rate_ft_per_hr,rate_sd_ft_per_hr,rn_in_per_rev,"
         "rn_sd_in_per_rev,vibration_axial_rms_g,vibration_transverse_rms_g,"
         "vibration_longitudinal_rms_g,bailing_air_psi,samples,valid_fraction\n"
      << std::setprecision(8);
  const auto cell = [&](double v) -> std::ostream& {
    if (std::isfinite(v)) out << v;
    return out;
  };
  for (const LogObservations& log : all) {
    int state = 0;
    for (const regression::Observation& o : log.observations) {
      out << std::filesystem::path(log.log).filename().string() << ',' << ++state << ','
          << o.state.test << ',' << o.state.stepped << ',' << o.state.start_s << ','
          << o.state.end_s << ',';
      cell(o.depth_ft) << ',' << o.rock << ',';
      for (const double v :
           {o.feed_psi, o.feed_sd_psi, o.rpm, o.rpm_sd, o.rot_psi, o.rot_sd_psi, o.dist_psi,
            o.dist_sd_psi, o.rate_ft_per_hr, o.rate_sd_ft_per_hr, o.rn_in_per_rev,
            o.rn_sd_in_per_rev, o.vibration_axial_rms_g, o.vibration_transverse_rms_g,
            o.vibration_longitudinal_rms_g, o.bailing_air_psi}) {
        cell(v) << ',';
      }
      out << o.samples << ',' << o.valid_fraction << '\n';
    }
  }
}

void RunObserve(const ObserveOptions& o) {
  const model::Strata strata = model::ReadStrataFile(o.strata_path);
  regression::SeriesSettings settings;
  if (!o.model_path.empty())
    settings.friction = model::ReadModelFile(o.model_path).rotation_friction;
  std::vector<LogObservations> all;
  for (const std::string& log : o.logs) {
    const regression::AnalysisSeries series =
        regression::DeriveSeriesOfFile(log, o.map_path, settings);
    const regression::SegmentationReport report = regression::FindStates(series);
    all.push_back({log, regression::Observe(series, report.states, strata)});
    std::cout << log << ": " << report.states.size() << " states (from "
              << (report.used_speed_setpoint ? "the speed set-point" : "the measured speed")
              << " and " << (report.used_feed_setpoint ? "the feed set-point" : "the measured feed")
              << ")\n";
  }
  WriteFileAtomically(o.output_path, [&](std::ostream& out) { WriteObservationsCsv(all, out); });
  std::cout << "Wrote " << o.output_path << "\n";
}

}  // namespace

void AddObserveCommand(CLI::App& app) {
  auto o = std::make_shared<ObserveOptions>();
  CLI::App* observe = app.add_subcommand(
      "observe",
      "Find the 30 s states of test logs and average each into one observation (section 5.1)");
  observe->add_option("LOG", o->logs, "Recordings")->required();
  observe->add_option("--channels", o->map_path,
                      "Channel map for every LOG; default each one's sidecar");
  observe->add_option("--strata", o->strata_path, "Strata file giving the rock by depth")
      ->required();
  observe->add_option("--model", o->model_path, "Model whose friction line gives P_dist (eq 5.9)");
  observe->add_option("-o,--output", o->output_path, "Observations CSV to write")->required();
  observe->callback([o] { RunObserve(*o); });
}

}  // namespace drillkit::cli
