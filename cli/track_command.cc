#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/plot.h"
#include "cli/table.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/output_set.h"
#include "core/standard_io.h"
#include "pipeline/track_fleet.h"
#include "store/fleet_store.h"

namespace drillkit::cli {
namespace {

struct TrackOptions {
  std::string manifest_path;
  std::string store_path;
  std::string model_path;
  std::string output_path;
  std::string table_path;
  std::string plot_dir;
  regression::TrackSettings settings;
};

// K per hole with its 95 % interval, the filtered level with its band of two standard
// deviations, and the alarms, against the hole's place in the bit's life.
std::string TrackSvg(const pipeline::BitTrack& bit, const pipeline::RockTrack& rock) {
  std::vector<std::pair<double, double>> k, level, upper, lower, alarms;
  std::string bars = "$bars << EOD\n";
  for (std::size_t i = 0; i < rock.points.size(); ++i) {
    const regression::TrackPoint& p = rock.points[i];
    const double x = static_cast<double>(i + 1);
    k.emplace_back(x, std::exp(p.hole.ln_k));
    bars += Significant(x) + ' ' + Significant(std::exp(p.hole.ln_k)) + ' ' +
            Significant(std::exp(p.hole.ln_k - 1.96 * p.hole.se)) + ' ' +
            Significant(std::exp(p.hole.ln_k + 1.96 * p.hole.se)) + '\n';
    level.emplace_back(x, std::exp(p.level));
    upper.emplace_back(x, std::exp(p.level + 2.0 * p.level_sd));
    lower.emplace_back(x, std::exp(p.level - 2.0 * p.level_sd));
    if (p.alarm) alarms.emplace_back(x, std::exp(p.hole.ln_k));
  }
  bars += "EOD\n";
  std::string script = "set terminal svg size 900,420 font 'Sans,11' background '#ffffff'\n";
  script += DataBlock("k", k) + DataBlock("level", level) + DataBlock("upper", upper) +
            DataBlock("lower", lower) + DataBlock("alarms", alarms.empty() ? k : alarms) + bars;
  script += "set title 'K of " + rock.rock + ", rig " + (bit.rig.empty() ? "-" : bit.rig) +
            ", bit " + (bit.bit.empty() ? "-" : bit.bit) + "' noenhanced\n";
  script += "set xlabel 'hole of the bit, in drilling order'\nset ylabel 'K (eq 5.2)'\n";
  script += "set key top right\nset grid\n";
  script +=
      "plot $upper with lines lc rgb '#9ecae1' title 'level +- 2 sd', "
      "$lower with lines lc rgb '#9ecae1' notitle, "
      "$level with lines lw 2 lc rgb '#08519c' title 'Kalman level', "
      "$bars using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb 'black' title 'hole (95 %)'";
  script += alarms.empty() ? "\n"
                           : ", $alarms with points pt 6 ps 2.5 lw 2 lc rgb '#cb181d' "
                             "title 'wear alarm'\n";
  return GnuplotSvg(script);
}

// A bench's holes at their collars, coloured by the rock recognised over most of each hole's
// depth (`rock`), or by the hole's drillability index (`drillability`), each labelled.
std::string BenchMapSvg(const pipeline::BenchMap& bench, bool rock) {
  // Rock ids and hole names are plain text (no subscripts at '_').
  std::string script =
      "set terminal svg size 760,640 font 'Sans,11' background '#ffffff'\nset termoption "
      "noenhanced\n";
  const std::string name = bench.bench.empty() ? "-" : bench.bench;
  std::string labels = "$labels << EOD\n";
  for (const pipeline::MapHole& h : bench.holes) {
    labels += Significant(h.east_ft) + ' ' + Significant(h.north_ft) + " \"" + h.hole + "\"\n";
  }
  labels += "EOD\n";
  std::string plot = "plot ";
  if (rock) {
    std::vector<std::string> rocks;
    for (const pipeline::MapHole& h : bench.holes) {
      const std::string r = h.rock.empty() ? "not recognised" : h.rock;
      if (std::find(rocks.begin(), rocks.end(), r) == rocks.end()) rocks.push_back(r);
    }
    for (std::size_t r = 0; r < rocks.size(); ++r) {
      std::vector<std::pair<double, double>> points;
      for (const pipeline::MapHole& h : bench.holes) {
        if ((h.rock.empty() ? "not recognised" : h.rock) == rocks[r])
          points.emplace_back(h.east_ft, h.north_ft);
      }
      const std::string block = "rock" + std::to_string(r);
      script += DataBlock(block, points);
      plot += "$" + block + " with points pt 7 ps 2.5 title '" + rocks[r] + "', ";
    }
    script += "set title 'Bench " + name + ": the rock over most of each hole'\n";
  } else {
    std::string data = "$index << EOD\n";
    for (const pipeline::MapHole& h : bench.holes) {
      if (std::isfinite(h.drillability_in_per_rev_per_kpsi)) {
        data += Significant(h.east_ft) + ' ' + Significant(h.north_ft) + ' ' +
                Significant(h.drillability_in_per_rev_per_kpsi) + '\n';
      }
    }
    script += data + "EOD\n";
    script += "set title 'Bench " + name + ": drillability (R/5N)/(W/1000)'\n";
    script +=
        "set cblabel 'in/rev per kpsi'\nset palette defined (0 '#fde725', 1 '#21918c', 2 "
        "'#440154')\n";
    plot += "$index using 1:2:3 with points pt 7 ps 2.5 lc palette notitle, ";
  }
  script += labels;
  script += "set xlabel 'collar east, ft'\nset ylabel 'collar north, ft'\nset size ratio -1\n";
  script += "set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\nset grid\nset key outside\n";
  script += plot + "$labels using 1:2:3 with labels offset 0,1.4 notitle\n";
  return GnuplotSvg(script);
}

void RunTrack(const TrackOptions& o) {
  if (o.manifest_path.empty() == o.store_path.empty()) {
    throw InputError(o.manifest_path.empty() ? "track" : o.manifest_path, "arguments",
                     "expected a batch manifest or --store, one of the two: with --store the "
                     "holes and their observations come from the store batch --store filled");
  }
  std::vector<pipeline::Hole> holes;
  pipeline::HoleSource source;
  std::optional<store::FleetStore> fleet;
  if (o.store_path.empty()) {
    if (std::filesystem::path(o.manifest_path).extension() == ".csv") {
      throw InputError(o.manifest_path, "",
                       "expected a drillkit.batch/1 manifest (JSON): a CSV of holes has no "
                       "output_dir to find their observations in");
    }
    const pipeline::Manifest manifest =
        pipeline::ManifestFromJson(ReadJsonFile(o.manifest_path), o.manifest_path);
    holes = manifest.holes;
    source = pipeline::HolesInFolders(manifest.output_dir);
  } else {
    if (!std::filesystem::exists(o.store_path)) {
      throw InputError(o.store_path, "", "expected a fleet store that batch --store filled");
    }
    fleet.emplace(o.store_path);
    for (const store::StoredHole& s : fleet->Holes()) holes.push_back(s.hole);
    if (holes.empty()) throw InputError(o.store_path, "holes", "expected at least one hole");
    source = [&fleet](const pipeline::Hole& h) {
      return pipeline::HoleData{
          fleet->Observations(h.id),
          "no observations in the store (its observe step has not run, or failed)",
          fleet->Recognized(h.id)};
    };
  }
  const model::DrillModel model = ReadModelInFeedPressure(o.model_path, "tracking");
  const pipeline::FleetTrack track = pipeline::TrackFleet(holes, source, model, o.settings);
  OutputSet outputs;
  const nlohmann::json document = pipeline::FleetTrackJson(track, o.settings);
  outputs.Write(o.output_path, [&](std::ostream& out) { out << document.dump(2) << '\n'; });
  if (!o.table_path.empty()) {
    outputs.Write(o.table_path,
                  [&](std::ostream& out) { pipeline::WriteFleetTrackCsv(track, out); });
  }
  int plots = 0;
  if (!o.plot_dir.empty()) {
    std::filesystem::create_directories(o.plot_dir);
    for (const pipeline::BitTrack& bit : track.bits) {
      for (const pipeline::RockTrack& rock : bit.rocks) {
        const std::string name =
            pipeline::SafeName((bit.rig.empty() ? "" : bit.rig + "_") +
                               (bit.bit.empty() ? "" : bit.bit + "_") + rock.rock + ".svg");
        const std::string svg = TrackSvg(bit, rock);
        outputs.Write((std::filesystem::path(o.plot_dir) / name).string(),
                      [&](std::ostream& out) { out << svg; });
        ++plots;
      }
    }
  }
  int maps = 0;
  if (!o.plot_dir.empty()) {
    for (const pipeline::BenchMap& bench : track.benches) {
      for (const bool rock : {true, false}) {
        const std::string name =
            pipeline::SafeName("bench-" + (bench.bench.empty() ? std::string("-") : bench.bench) +
                               (rock ? ".rock.svg" : ".drillability.svg"));
        const std::string svg = BenchMapSvg(bench, rock);
        outputs.Write((std::filesystem::path(o.plot_dir) / name).string(),
                      [&](std::ostream& out) { out << svg; });
        ++maps;
      }
    }
  }
  outputs.Commit();
  if (fleet) fleet->PutTrack(track, o.settings, o.model_path);
  int alarms = 0;
  for (const pipeline::BitTrack& bit : track.bits) {
    std::cout << "rig " << (bit.rig.empty() ? "-" : bit.rig) << ", bit "
              << (bit.bit.empty() ? "-" : bit.bit) << ": " << bit.holes.size() << " holes\n";
    for (const pipeline::RockTrack& rock : bit.rocks) {
      const regression::TrackPoint& last = rock.points.back();
      std::cout << "  " << rock.rock << ": " << rock.points.size() << " holes, K "
                << Significant(std::exp(rock.points.front().level), 4) << " -> "
                << Significant(std::exp(last.level), 4) << " (+- "
                << Fixed(100.0 * 2.0 * last.level_sd, 1) << " %)";
      for (const std::string& hole : rock.alarms) std::cout << ", WEAR ALARM at " << hole;
      std::cout << "\n";
      alarms += static_cast<int>(rock.alarms.size());
    }
  }
  for (const std::string& s : track.skipped) std::cout << "Skipped " << s << "\n";
  std::cout << "Wrote " << DisplayPath(o.output_path);
  if (!o.table_path.empty()) std::cout << ", " << DisplayPath(o.table_path);
  if (plots + maps > 0) {
    std::cout << " and the plots in " << o.plot_dir << " (" << plots << " tracks";
    if (maps > 0) std::cout << ", " << maps << " bench maps";
    std::cout << ")";
  }
  if (fleet) std::cout << ", and the track into " << DisplayPath(o.store_path);
  std::cout << " (" << alarms << " wear alarms)\n";
  std::size_t tracked = 0;
  for (const pipeline::BitTrack& bit : track.bits) tracked += bit.rocks.size();
  if (tracked == 0) {
    throw NoResultError("no rock was tracked in any hole (above): the track holds no K");
  }
  bool missing = false;
  for (const std::string& s : track.skipped) missing = missing || s.rfind("hole ", 0) == 0;
  if (missing) throw NoResultError("some holes were not tracked (above): their tracks are partial");
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* command = app.add_subcommand(
      "track",
      "Follow each rock's K across each rig and bit's holes of a batch (Kalman filter) and "
      "alarm when it keeps falling (CUSUM: bit wear)");
  command->add_option("manifest", o->manifest_path,
                      "The drillkit.batch/1 manifest batch ran (holes in drilling order, "
                      "each hole's rig and bit)");
  command->add_option("--store", o->store_path,
                      "Fleet store batch --store filled: the holes and observations come from it, "
                      "and the track and its alarms go into it (instead of a manifest)");
  command->add_option("--model", o->model_path, "Model whose exponents x, y are held")->required();
  command->add_option("-o,--output", o->output_path, "Track to write (drillkit.track/1)")
      ->required();
  command->add_option("--table", o->table_path, "One CSV row per rig, bit, rock and hole");
  command->add_option("--plot-dir", o->plot_dir, "Folder for one SVG per rig, bit and rock");
  command
      ->add_option("--process-sd", o->settings.process_sd_ln,
                   "ln K's random walk per hole without wear")
      ->check(Positive())
      ->capture_default_str();
  command
      ->add_option("--hole-sd", o->settings.hole_sd_ln,
                   "ln K's scatter from hole to hole beyond each hole's standard error")
      ->capture_default_str();
  command->add_option("--cusum-k", o->settings.cusum_k, "CUSUM allowance, in standard deviations")
      ->capture_default_str();
  command->add_option("--cusum-h", o->settings.cusum_h, "CUSUM threshold, in standard deviations")
      ->check(Positive())
      ->capture_default_str();
  command->callback([o] { RunTrack(*o); });
}

}  // namespace drillkit::cli
