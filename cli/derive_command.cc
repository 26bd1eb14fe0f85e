#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "acquisition/depth.h"
#include "acquisition/quantity.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "regression/analysis_series.h"

namespace drillkit::cli {
namespace {

struct DeriveOptions {
  std::string recording_path;
  std::string map_path;
  std::string model_path;
  std::string output_path;
  UnitSystem units = UnitSystem::kDrillkit;
};

void WriteSeriesCsv(const regression::AnalysisSeries& series, std::ostream& out) {
  out << "time_s,depth_ft,feed_psi,rpm,rot_psi,dist_psi,rate_ft_per_hr,rn_in_per_rev,on_bottom";
  // Every column names its unit: the channel's name and drillkit's unit for its quantity.
  for (std::size_t c = 0; c < series.other_names.size(); ++c) {
    const std::string& name = series.other_names[c];
    std::string unit(acquisition::InternalUnit(series.other_quantities[c]));
    if (const auto slash = unit.find('/'); slash != std::string::npos) {
      unit.replace(slash, 1, "_per_");  // ft/hr as rate_ft_per_hr is
    }
    const bool named =
        unit.empty() || (name.size() > unit.size() &&
                         name.compare(name.size() - unit.size(), unit.size(), unit) == 0);
    out << ',' << CsvField(named ? name : name + "_" + unit);
  }
  out << '\n' << std::setprecision(8);
  const auto cell = [&](double v) -> std::ostream& {
    if (std::isfinite(v)) {
      out << v;
    }
    return out;
  };
  for (std::size_t m = 0; m < series.rows.size(); ++m) {
    const regression::SeriesRow& r = series.rows[m];
    out << r.time_s << ',';
    cell(r.depth_ft) << ',';
    cell(r.feed_psi) << ',';
    cell(r.rpm) << ',';
    cell(r.rot_psi) << ',';
    cell(r.dist_psi) << ',';
    cell(r.rate_ft_per_hr) << ',';
    cell(r.rn_in_per_rev) << ',' << (r.on_bottom ? 1 : 0);
    for (const double v : series.OthersOf(m)) {
      out << ',';
      cell(v);
    }
    out << '\n';
  }
}

void RunDerive(const DeriveOptions& o) {
  regression::SeriesSettings settings;
  if (!o.model_path.empty())
    settings.friction = model::ReadModelFile(o.model_path).rotation_friction;
  const regression::AnalysisSeries series =
      regression::DeriveSeriesOfFile(o.recording_path, o.map_path, settings);
  WriteFileAtomically(o.output_path, [&](std::ostream& out) {
    WriteCsvIn(o.units, out, [&](std::ostream& csv) { WriteSeriesCsv(series, csv); });
  });
  std::cout << "Wrote " << DisplayPath(o.output_path) << ": " << series.rows.size() << " rows at "
            << Significant(series.rate_hz) << " Hz"
            << (settings.friction ? "" : " (no --model: dist_psi left empty)") << "\n"
            << "  anti-alias -3 dB at " << Significant(series.anti_alias_minus3db_hz, 4)
            << " Hz, depth FIR -3 dB at " << Significant(series.depth_fir_minus3db_hz, 4) << " Hz; "
            << acquisition::DepthSourceText(series.depth_source) << "\n";
}

}  // namespace

void AddDeriveCommand(CLI::App& app) {
  auto o = std::make_shared<DeriveOptions>();
  CLI::App* derive = app.add_subcommand(
      "derive",
      "Write the 10 Hz analysis series: anti-aliased channels, depth, penetration rate, R/N");
  derive->add_option("LOG", o->recording_path, "Recording")->required();
  derive->add_option("--channels", o->map_path,
                     "Channel map; default NAME.channels.json beside LOG");
  derive->add_option("--model", o->model_path, "Model whose friction line gives P_dist (eq 5.9)");
  derive->add_option("-o,--output", o->output_path, "CSV to write")->required();
  AddUnitsOption(*derive, o->units);
  derive->callback([o] { RunDerive(*o); });
}

}  // namespace drillkit::cli
