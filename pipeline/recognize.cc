#include "pipeline/recognize.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numbers>

#include "acquisition/channel_map.h"
#include "acquisition/depth.h"
#include "acquisition/sources.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/number_format.h"
#include "pipeline/synth_recording.h"

namespace drillkit::pipeline {
namespace {

// The series recognition reads: P_dist from the model's friction line, no other channels.
regression::SeriesSettings SeriesFor(const model::DrillModel& model) {
  regression::SeriesSettings settings;
  settings.friction = model.rotation_friction;
  settings.others = std::vector<acquisition::Quantity>{};
  return settings;
}

}  // namespace

void DrillingSampleCollector::Take(std::span<const regression::SeriesRow> rows,
                                   std::span<const double>) {
  for (const regression::SeriesRow& row : rows) {
    if (!row.on_bottom || !(row.hole_depth_ft >= 0.0) ||
        !(row.rpm >= acquisition::kMinDrillingRpm) || !(row.feed_psi > 0.0) ||
        !(row.rate_ft_per_hr > 0.0) || !std::isfinite(row.rate_ft_per_hr)) {
      continue;
    }
    samples_.push_back(
        {row.hole_depth_ft, row.feed_psi, row.rpm, row.rate_ft_per_hr, row.dist_psi});
  }
}

SynthesizedColumn SynthesizeRandomColumn(const model::DrillModel& model,
                                         const sim::RandomColumnSettings& column,
                                         sim::Protocol protocol,
                                         const std::string& path) {
  sim::RandomColumnSettings settings = column;
  settings.top_ft = protocol.start_depth_ft;
  sim::RandomColumn drawn = sim::DrawRandomColumn(model, settings);
  protocol.end_depth_ft = drawn.truth.bottom_ft();
  SynthRecordingOptions options;
  options.seed = column.seed;
  const SynthRecording recording =
      WriteSyntheticRecording(drawn.plant_model, drawn.plant_strata, protocol, options, path);
  const auto reader = regression::OpenSeriesReader(path, recording.map, path);
  DrillingSampleCollector collector;
  regression::StreamSeries(*reader, path, SeriesFor(model), collector);
  return {std::move(drawn.truth), std::move(collector.samples())};
}

RecognizedLogs RecognizeLogs(const model::DrillModel& model,
                             const std::vector<std::string>& logs,
                             const std::string& map_path,
                             const regression::RecognitionSettings& settings) {
  RecognizedLogs out;
  std::vector<std::vector<regression::DrillingSample>> holes;
  for (const std::string& log : logs) {
    const std::string map_file = acquisition::ResolveChannelMap(log, map_path);
    const acquisition::ChannelMap map = acquisition::ReadChannelMap(map_file);
    // A LAS file says itself how it is indexed; a text export's map says so.
    if (acquisition::IsLas(log) || map.csv.index == acquisition::CsvLayout::Index::kDepth) {
      const acquisition::RecordingReader reader(log, map, map_file, {}, "recognition");
      if (reader.info().depth_indexed) {
        throw InputError(log, "index",
                         "expected a time-indexed log: recognize places interfaces by the "
                         "samples of the 10 Hz series, which a depth-indexed log does not have");
      }
    }
    // The drilling samples as the series streams: the series itself is never held.
    const auto reader = regression::OpenSeriesReader(log, map, map_file);
    DrillingSampleCollector collector;
    for (const std::string& warning :
         regression::StreamSeries(*reader, map_file, SeriesFor(model), collector)) {
      out.messages.push_back(log + ": warning: " + warning);
    }
    holes.push_back(std::move(collector.samples()));
    if (holes.back().empty()) {
      throw InputError(log, "samples",
                       "expected drilling samples (on bottom, turning at least " +
                           std::to_string(static_cast<int>(acquisition::kMinDrillingRpm)) +
                           " rev/min, R known), found none");
    }
    out.messages.push_back(log + ": " + std::to_string(holes.back().size()) +
                           " drilling samples at " + Significant(collector.rate_hz()) + " Hz, " +
                           Fixed(holes.back().front().depth_ft, 2) + " to " +
                           Fixed(holes.back().back().depth_ft, 2) + " ft");
  }
  out.recognition = regression::RecognizeRock(model, holes, settings);
  if (holes.size() > 1) {
    // Neighbouring holes: each recognised alone too. Where they agree on the column, its
    // interfaces go at their mean depth with their spread; the pooled column stands where not.
    std::vector<regression::Recognition> each;
    for (const auto& hole : holes)
      each.push_back(regression::RecognizeRock(model, {hole}, settings));
    if (auto agreed = regression::AgreedColumn(each)) {
      out.recognition.layers = std::move(*agreed);
      out.recognition.notes.push_back(
          "the " + std::to_string(holes.size()) + " logs agree on a column of " +
          std::to_string(out.recognition.layers.size()) +
          " layers: each interface at its mean depth over them, top_sd_ft its spread");
    } else {
      std::string columns;
      for (std::size_t h = 0; h < each.size(); ++h) {
        columns += (h ? "; " : "") + logs[h] + ":";
        for (const regression::RecognizedLayer& l : each[h].layers) columns += " " + l.rock;
      }
      out.recognition.notes.push_back("the logs' columns differ (" + columns +
                                      "): the column of their pooled evidence is written");
    }
  }
  return out;
}

nlohmann::json RecognizedStrataJson(const regression::Recognition& recognition,
                                    const std::string& description) {
  nlohmann::json layers = nlohmann::json::array();
  for (const regression::RecognizedLayer& layer : recognition.layers) {
    nlohmann::json entry = {{"top_ft", layer.top_ft},
                            {"bottom_ft", layer.bottom_ft},
                            {"rock", layer.rock},
                            {"confidence", layer.confidence}};
    if (layer.top_sd_ft > 0.0) entry["top_sd_ft"] = layer.top_sd_ft;
    layers.push_back(entry);
  }
  return {{"schema", "drillkit.strata/1"}, {"description", description}, {"layers", layers}};
}

double TealeSpecificEnergyPsi(const model::Hydraulics& hydraulics,
                              double bit_diameter_in,
                              double feed_psi,
                              double rpm,
                              double dist_psi,
                              double rate_ft_per_hr) {
  const double area_in2 = std::numbers::pi * bit_diameter_in * bit_diameter_in / 4.0;
  const double thrust_lbf = hydraulics.feed_area_in2 * feed_psi;
  const double torque_in_lbf = 12.0 * hydraulics.torque_ft_lbf_per_psi * dist_psi;
  const double rate_in_per_min = rate_ft_per_hr * 12.0 / 60.0;
  return thrust_lbf / area_in2 +
         2.0 * std::numbers::pi * rpm * torque_in_lbf / (area_in2 * rate_in_per_min);
}

double DrillabilityInPerRevPerKpsi(double feed_psi, double rpm, double rate_ft_per_hr) {
  return rate_ft_per_hr / (5.0 * rpm) / (feed_psi / 1000.0);
}

void WriteRecognitionCsv(const regression::Recognition& recognition,
                         const model::DrillModel& model,
                         std::ostream& out) {
  const bool teale = model.rig.hydraulics.has_value() && model.rig.bit_diameter_in > 0.0;
  out << "depth_from_ft,depth_to_ft,samples,feed_psi,rpm,rate_ft_per_hr,dist_psi,rock,"
         "probability,interval_rock,interval_probability";
  for (const std::string& state : recognition.states) out << ",p_" << state;
  out << ",specific_energy_psi,drillability_in_per_rev_per_kpsi\n" << std::setprecision(8);
  auto number = [&](double v) {
    out << ',';
    if (std::isfinite(v)) out << v;
  };
  for (const regression::RecognizedInterval& r : recognition.intervals) {
    out << r.from_ft << ',' << r.to_ft << ',' << r.samples;
    number(r.w);
    number(r.rpm);
    number(r.rate_ft_per_hr);
    number(r.dist_psi);
    out << ',' << CsvField(recognition.states[static_cast<std::size_t>(r.best)]);
    number(r.posterior[static_cast<std::size_t>(r.best)]);
    out << ',' << CsvField(recognition.states[static_cast<std::size_t>(r.interval_best)]);
    number(r.interval_posterior[static_cast<std::size_t>(r.interval_best)]);
    for (const double p : r.posterior) number(p);
    number(teale ? TealeSpecificEnergyPsi(*model.rig.hydraulics, model.rig.bit_diameter_in, r.w,
                                          r.rpm, r.dist_psi, r.rate_ft_per_hr)
                 : std::numeric_limits<double>::quiet_NaN());
    number(DrillabilityInPerRevPerKpsi(r.w, r.rpm, r.rate_ft_per_hr));
    out << '\n';
  }
}

}  // namespace drillkit::pipeline
