#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "acquisition/channel_map.h"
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

// Writes the series' rows as they are made, none kept.
class SeriesCsvWriter final : public regression::SeriesConsumer {
 public:
  explicit SeriesCsvWriter(std::ostream& out) : out_(out) {}

  void Begin(const regression::SeriesLayout& layout) override {
    layout_ = layout;
    out_ << "time_s,depth_ft,feed_psi,rpm,rot_psi,dist_psi,rate_ft_per_hr,rn_in_per_rev,on_bottom";
    // Every column names its unit: the channel's name and drillkit's unit for its quantity.
    for (std::size_t c = 0; c < layout.other_names.size(); ++c) {
      const std::string& name = layout.other_names[c];
      std::string unit(acquisition::InternalUnit(layout.other_quantities[c]));
      if (const auto slash = unit.find('/'); slash != std::string::npos) {
        unit.replace(slash, 1, "_per_");  // ft/hr as rate_ft_per_hr is
      }
      const bool named =
          unit.empty() || (name.size() > unit.size() &&
                           name.compare(name.size() - unit.size(), unit.size(), unit) == 0);
      out_ << ',' << CsvField(named ? name : name + "_" + unit);
    }
    out_ << '\n' << std::setprecision(8);
  }

  void Take(std::span<const regression::SeriesRow> rows, std::span<const double> others) override {
    const auto cell = [&](double v) -> std::ostream& {
      if (std::isfinite(v)) out_ << v;
      return out_;
    };
    const std::size_t width = layout_.other_names.size();
    for (std::size_t m = 0; m < rows.size(); ++m) {
      const regression::SeriesRow& r = rows[m];
      out_ << r.time_s << ',';
      cell(r.depth_ft) << ',';
      cell(r.feed_psi) << ',';
      cell(r.rpm) << ',';
      cell(r.rot_psi) << ',';
      cell(r.dist_psi) << ',';
      cell(r.rate_ft_per_hr) << ',';
      cell(r.rn_in_per_rev) << ',' << (r.on_bottom ? 1 : 0);
      for (const double v : others.subspan(m * width, width)) {
        out_ << ',';
        cell(v);
      }
      out_ << '\n';
    }
    rows_ += rows.size();
  }

  const regression::SeriesLayout& layout() const { return layout_; }
  std::size_t rows() const { return rows_; }

 private:
  std::ostream& out_;
  regression::SeriesLayout layout_;
  std::size_t rows_ = 0;
};

void RunDerive(const DeriveOptions& o) {
  regression::SeriesSettings settings;
  if (!o.model_path.empty())
    settings.friction = model::ReadModelFile(o.model_path).rotation_friction;
  const std::string map_file = acquisition::ResolveChannelMap(o.recording_path, o.map_path);
  const auto reader = regression::OpenSeriesReader(o.recording_path,
                                                   acquisition::ReadChannelMap(map_file), map_file);
  // The rows go to the file as they are made: a long log's series is never held.
  regression::SeriesLayout layout;
  std::size_t rows = 0;
  std::vector<std::string> warnings;
  WriteFileAtomically(o.output_path, [&](std::ostream& out) {
    WriteCsvIn(o.units, out, [&](std::ostream& csv) {
      SeriesCsvWriter writer(csv);
      warnings = regression::StreamSeries(*reader, map_file, settings, writer);
      layout = writer.layout();
      rows = writer.rows();
    });
  });
  std::cout << "Wrote " << DisplayPath(o.output_path) << ": " << rows << " rows at "
            << Significant(layout.rate_hz) << " Hz"
            << (settings.friction ? "" : " (no --model: dist_psi left empty)") << "\n"
            << "  anti-alias -3 dB at " << Significant(layout.anti_alias_minus3db_hz, 4)
            << " Hz, depth FIR -3 dB at " << Significant(layout.depth_fir_minus3db_hz, 4) << " Hz; "
            << acquisition::DepthSourceText(layout.depth_source) << "\n";
  for (const std::string& warning : warnings)
    std::cout << DisplayPath(o.recording_path) << ": warning: " << warning << "\n";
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
