#include "pipeline/track_fleet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>

#include "core/csv.h"
#include "regression/observation_table.h"

namespace drillkit::pipeline {

ObservationSource ObservationsInFolders(const std::string& output_dir) {
  return [output_dir](const Hole& h) {
    const std::filesystem::path file =
        std::filesystem::path(output_dir) / h.id / "observations.csv";
    if (!std::filesystem::exists(file)) {
      return HoleObservations{std::nullopt,
                              "no " + file.string() + " (its observe step has not run, or failed)"};
    }
    return HoleObservations{regression::ReadObservationsCsv(file.string()), ""};
  };
}

FleetTrack TrackFleet(const std::vector<Hole>& holes,
                      const ObservationSource& observations,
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
    const HoleObservations found = observations(h);
    if (!found.table) {
      out.skipped.push_back("hole " + h.id + ": " + found.missing);
      continue;
    }
    const regression::ObservationTable& table = *found.table;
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
  return {{"schema", "drillkit.track/1"},
          {"settings",
           {{"process_sd_ln", s.process_sd_ln},
            {"hole_sd_ln", s.hole_sd_ln},
            {"cusum_k", s.cusum_k},
            {"cusum_h", s.cusum_h},
            {"min_observations", s.min_observations}}},
          {"bits", bits},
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
