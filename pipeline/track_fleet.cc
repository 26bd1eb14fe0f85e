#include "pipeline/track_fleet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>

#include "core/csv.h"
#include "pipeline/recognize.h"
#include "regression/observation_table.h"

namespace drillkit::pipeline {

HoleSource HolesInFolders(const std::string& output_dir) {
  return [output_dir](const Hole& h) {
    const std::filesystem::path dir = std::filesystem::path(output_dir) / h.id;
    HoleData data;
    const std::filesystem::path recognized = dir / "recognized.strata.json";
    if (std::filesystem::exists(recognized)) {
      data.recognized = model::ReadStrataFile(recognized.string());
    }
    const std::filesystem::path file = dir / "observations.csv";
    if (std::filesystem::exists(file)) {
      data.observations = regression::ReadObservationsCsv(file.string());
    } else {
      data.missing = "no " + file.string() + " (its observe step has not run, or failed)";
    }
    return data;
  };
}

namespace {

// The hole's place on its bench's map: the rock of most of its recognised depth, and the
// depth-weighted mean drillability of its observations with W, N and R positive.
MapHole OnTheMap(const Hole& h, const HoleData& data) {
  MapHole m{h.id,
            *h.collar_east_ft,
            *h.collar_north_ft,
            "",
            0.0,
            std::numeric_limits<double>::quiet_NaN()};
  if (data.recognized) {
    std::map<std::string, double> thickness;
    double total = 0.0;
    for (const model::Layer& layer : data.recognized->layers()) {
      thickness[layer.rock_id] += layer.bottom_ft - layer.top_ft;
      total += layer.bottom_ft - layer.top_ft;
    }
    for (const auto& [rock, ft] : thickness) {
      if (ft / total > m.rock_share) {
        m.rock = rock;
        m.rock_share = ft / total;
      }
    }
  }
  if (data.observations &&
      data.observations->quantities.w == acquisition::Quantity::kFeedPressure) {
    double sum = 0.0, weight = 0.0;
    for (const regression::Observation& o : data.observations->rows) {
      if (!(o.w > 0.0 && o.rpm > 0.0 && o.rate_ft_per_hr > 0.0)) continue;  // as eq 5.2 takes
      const double index = DrillabilityInPerRevPerKpsi(o.w, o.rpm, o.rate_ft_per_hr);
      const double span = o.depth_to_ft - o.depth_from_ft;
      sum += (span > 0.0 ? span : 1.0) * index;
      weight += span > 0.0 ? span : 1.0;
    }
    if (weight > 0.0) m.drillability_in_per_rev_per_kpsi = sum / weight;
  }
  return m;
}

}  // namespace

FleetTrack TrackFleet(const std::vector<Hole>& holes,
                      const HoleSource& source,
                      const model::DrillModel& model,
                      const regression::TrackSettings& settings) {
  settings.Validate();
  FleetTrack out;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::vector<std::map<std::string, std::vector<regression::HoleLnK>>> estimates;
  std::map<std::string, bool> unknown_rocks;
  for (const Hole& h : holes) {
    const auto key = std::make_pair(h.rig, h.bit);
    auto [at, added] = index.try_emplace(key, out.bits.size());
    if (added) {
      out.bits.push_back({h.rig, h.bit, {}, {}});
      estimates.emplace_back();
    }
    const HoleData found = source(h);
    if (h.collar_east_ft && h.collar_north_ft) {
      auto bench = std::find_if(out.benches.begin(), out.benches.end(),
                                [&](const BenchMap& b) { return b.bench == h.bench; });
      if (bench == out.benches.end()) bench = out.benches.insert(bench, BenchMap{h.bench, {}});
      bench->holes.push_back(OnTheMap(h, found));
      if (!found.recognized) {
        out.skipped.push_back("bench map: hole " + h.id +
                              " has no recognised column (batch's recognize step has not run "
                              "or failed): drawn without its rock");
      }
    }
    if (!found.observations) {
      out.skipped.push_back("hole " + h.id + ": " + found.missing);
      continue;
    }
    const regression::ObservationTable& table = *found.observations;
    out.bits[at->second].holes.push_back(h.id);
    for (const regression::Observation& o : table.rows) {
      if (!model.rocks.contains(o.rock)) unknown_rocks[o.rock] = true;
    }
    for (const auto& [id, rock] : model.rocks) {
      if (auto e = regression::EstimateHoleLnK(h.id, table.rows, id, rock.penetration_rate,
                                               settings.min_observations)) {
        estimates[at->second][id].push_back(*e);
        continue;
      }
      const std::string& rock_id = id;  // a structured binding, which a lambda cannot capture
      const auto seen =
          std::count_if(table.rows.begin(), table.rows.end(),
                        [&](const regression::Observation& o) { return o.rock == rock_id; });
      if (seen > 0) {
        out.skipped.push_back("rock " + id + " in hole " + h.id + ": " + std::to_string(seen) +
                              " observations, fewer than " +
                              std::to_string(settings.min_observations) + " usable");
      }
    }
  }
  for (const auto& [rock, unused] : unknown_rocks) {
    out.skipped.push_back("rock " + rock + ": not in the model, not tracked");
  }
  for (std::size_t b = 0; b < out.bits.size(); ++b) {
    for (const auto& [rock, holes] : estimates[b]) {
      RockTrack t{rock, regression::TrackLnK(holes, settings), {}};
      for (const regression::TrackPoint& p : t.points) {
        if (p.alarm) t.alarms.push_back(p.hole.hole);
      }
      out.bits[b].rocks.push_back(std::move(t));
    }
  }
  return out;
}

nlohmann::json FleetTrackJson(const FleetTrack& track, const regression::TrackSettings& s) {
  nlohmann::json bits = nlohmann::json::array();
  for (const BitTrack& b : track.bits) {
    nlohmann::json rocks = nlohmann::json::array();
    for (const RockTrack& r : b.rocks) {
      nlohmann::json holes = nlohmann::json::array();
      for (const regression::TrackPoint& p : r.points) {
        holes.push_back({{"hole", p.hole.hole},
                         {"observations", p.hole.observations},
                         {"ln_k", p.hole.ln_k},
                         {"se", p.hole.se},
                         {"level", p.level},
                         {"level_sd", p.level_sd},
                         {"z", p.z},
                         {"cusum", p.cusum},
                         {"alarm", p.alarm}});
      }
      rocks.push_back({{"rock", r.rock}, {"holes", holes}, {"alarms", r.alarms}});
    }
    bits.push_back({{"rig", b.rig}, {"bit", b.bit}, {"holes", b.holes}, {"rocks", rocks}});
  }
  nlohmann::json benches = nlohmann::json::array();
  for (const BenchMap& b : track.benches) {
    nlohmann::json holes = nlohmann::json::array();
    for (const MapHole& h : b.holes) {
      const double index = h.drillability_in_per_rev_per_kpsi;
      holes.push_back({{"hole", h.hole},
                       {"collar_east_ft", h.east_ft},
                       {"collar_north_ft", h.north_ft},
                       {"rock", h.rock},
                       {"rock_share", h.rock_share},
                       {"drillability_in_per_rev_per_kpsi",
                        std::isfinite(index) ? nlohmann::json(index) : nlohmann::json()}});
    }
    benches.push_back({{"bench", b.bench}, {"holes", holes}});
  }
  return {{"schema", "drillkit.track/1"},
          {"settings",
           {{"process_sd_ln", s.process_sd_ln},
            {"hole_sd_ln", s.hole_sd_ln},
            {"cusum_k", s.cusum_k},
            {"cusum_h", s.cusum_h},
            {"min_observations", s.min_observations}}},
          {"bits", bits},
          {"benches", benches},
          {"skipped", track.skipped}};
}

void WriteFleetTrackCsv(const FleetTrack& track, std::ostream& out) {
  out << "rig,bit,rock,hole,observations,ln_k,se,k,level,level_sd,z,cusum,alarm\n"
      << std::setprecision(10);
  for (const BitTrack& b : track.bits) {
    for (const RockTrack& r : b.rocks) {
      for (const regression::TrackPoint& p : r.points) {
        out << CsvField(b.rig) << ',' << CsvField(b.bit) << ',' << CsvField(r.rock) << ','
            << CsvField(p.hole.hole) << ',' << p.hole.observations << ',' << p.hole.ln_k << ','
            << p.hole.se << ',' << std::exp(p.hole.ln_k) << ',' << p.level << ',' << p.level_sd
            << ',' << p.z << ',' << p.cusum << ',' << (p.alarm ? 1 : 0) << '\n';
      }
    }
  }
}

}  // namespace drillkit::pipeline
