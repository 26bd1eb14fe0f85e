#include "cli/plot.h"

#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "acquisition/number_text.h"
#include "core/cleanup.h"
#include "core/csv.h"
#include "core/error.h"

namespace drillkit::cli {
namespace {

std::string Extension(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

// Single-quoted for gnuplot: a quote inside is doubled.
std::string Quoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

// Whether gnuplot's image at `path` is whole: an SVG closed by </svg>, a PNG ended by its
// IEND chunk. A full disk cuts either short while gnuplot may still exit 0.
bool CompleteImage(const std::string& path) {
  std::string tail = ReadWhole(path);
  if (tail.size() > 64) tail.erase(0, tail.size() - 64);
  while (!tail.empty() && std::isspace(static_cast<unsigned char>(tail.back()))) tail.pop_back();
  const auto ends_with = [&](std::string_view end) {
    return tail.size() >= end.size() &&
           tail.compare(tail.size() - end.size(), end.size(), end) == 0;
  };
  return ends_with("</svg>") || ends_with(std::string_view("IEND\xae\x42\x60\x82", 8));
}

// Runs gnuplot on `script`, its standard output to `stdout_path` ("" for none), and checks
// that it exited 0 and left a whole image at `image_path`. Its script and its complaints go
// to scratch files named for `target`, which also names the plot in messages.
void RunGnuplot(const std::string& script,
                const std::string& target,
                const std::string& stdout_path,
                const std::string& image_path) {
  const ScratchFile script_file(target + ".gp");
  {
    std::ofstream out(script_file.path());
    out << script;
    out.close();
    if (out.fail()) {
      throw InputError(target, "", "writing the gnuplot script failed (is the disk full?)");
    }
  }
  const ScratchFile errors(target + ".err");
  const int status =
      RunChildProcess({"gnuplot", script_file.path()}, "",
                      stdout_path.empty() ? "/dev/null" : stdout_path, errors.path());
  if (status == 127) throw Error("cannot run gnuplot (install the gnuplot-nox package)");
  std::string complaint = ReadWhole(errors.path());
  complaint = complaint.substr(0, complaint.find('\n'));
  if (status != 0) throw Error("gnuplot failed to draw " + target + ": " + complaint);
  if (!CompleteImage(image_path)) {
    throw InputError(target, "", "gnuplot's image is incomplete (is the disk full?)");
  }
}

constexpr const char* kLayerColours[] = {"#c8c8c8", "#f2d49b", "#e8b07a", "#b9d3ee", "#d8c3e6"};

}  // namespace

void CheckPlotPath(const std::string& path) {
  const std::string extension = Extension(path);
  if (extension != ".svg" && extension != ".png") {
    throw InputError(path, "file name", "expected a plot file ending in .svg or .png");
  }
}

void PlotRun(const sim::SimulationResult& result,
             const sim::Scenario& scenario,
             const model::DrillModel& model,
             const std::string& path,
             OutputSet& outputs) {
  CheckPlotPath(path);
  const std::string image = outputs.Reserve(path);
  const ScratchFile data(path + ".dat");
  {
    std::ofstream out(data.path());
    out << std::setprecision(7);
    for (const sim::Sample& s : result.samples) {
      out << s.depth_ft << ' ' << s.feed_psi << ' ' << s.feed_demand_psi << ' ' << s.rot_psi << ' '
          << s.rn_in_per_rev << ' ' << (s.mode == sim::Mode::kRotationPressure ? 1 : 0) << ' '
          << s.rpm << '\n';
    }
    out.close();
    if (out.fail())
      throw InputError(path, "", "writing the plot's data failed (is the disk full?)");
  }
  const double top_ft = scenario.start_depth_ft;
  const double bottom_ft = result.end_depth_ft > top_ft ? result.end_depth_ft : top_ft + 1.0;
  const auto& c = scenario.controller;
  std::ostringstream gp;
  gp << std::setprecision(7);
  if (Extension(path) == ".svg") {
    gp << "set terminal svg size 900,1100 dynamic font 'Sans,11'\n";
  } else {
    gp << "set terminal pngcairo size 900,1100 font 'Sans,10'\n";
  }
  gp << "set output " << Quoted(image) << "\n"
     << "set xrange [" << top_ft << ":" << bottom_ft << "]\n"
     << "set grid\nset key top right opaque\nset lmargin 12\n";
  int object = 1;
  for (std::size_t i = 0; i < scenario.strata.layers().size(); ++i) {
    const model::Layer& layer = scenario.strata.layers()[i];
    if (layer.bottom_ft <= top_ft || layer.top_ft >= bottom_ft) continue;
    gp << "set object " << object++ << " rect from " << layer.top_ft << ", graph 0 to "
       << layer.bottom_ft << ", graph 1 behind fillcolor rgb '" << kLayerColours[i % 5]
       << "' fillstyle solid 0.5 noborder\n";
  }
  gp << "set multiplot layout 4,1 title " << Quoted("drillkit simulate: " + scenario.name)
     << " noenhanced\n";
  const std::string file = Quoted(data.path());
  gp << "set ylabel 'feed W (psi)'\nset format x ''\n"
     << "plot " << file << " using 1:2 with lines lw 1.5 lc rgb '#1f4e9a' title 'W', " << file
     << " using 1:3 with lines dt 2 lc rgb '#777777' title 'W demand'\n"
     << "set ylabel 'rotation P_{rot} (psi)'\n"
     << "plot " << file << " using 1:4 with lines lw 1.5 lc rgb '#a0301e' title 'P_{rot}', "
     << c.rot_max_psi << " with lines dt 3 lc rgb 'black' title 'max " << c.rot_max_psi << "', "
     << c.rot_preset_psi << " with lines dt 2 lc rgb '#555555' title 'preset " << c.rot_preset_psi
     << "'\n"
     << "set ylabel 'R/N (in/rev)'\n"
     << "plot " << file << " using 1:5 with lines lw 1.5 lc rgb '#2e7d32' title 'R/N', "
     << c.rn_preset_in_per_rev << " with lines dt 2 lc rgb '#555555' title 'preset', "
     << c.rn_preset_in_per_rev + c.rn_hysteresis_in_per_rev
     << " with lines dt 3 lc rgb 'black' title 'preset + {/Symbol e}'\n"
     << "set ylabel 'mode'\nset format x '%g'\nset xlabel 'depth (ft)'\n";
  // Rock names in the mode panel, between its two levels.
  int label = 1;
  for (const model::Layer& layer : scenario.strata.layers()) {
    if (layer.bottom_ft <= top_ft || layer.top_ft >= bottom_ft) continue;
    const auto rock = model.rocks.find(layer.rock_id);
    const std::string name =
        rock == model.rocks.end() ? layer.rock_id : model::DisplayName(layer.rock_id, rock->second);
    gp << "set label " << label++ << " " << Quoted(name) << " at "
       << 0.5 * (std::max(layer.top_ft, top_ft) + std::min(layer.bottom_ft, bottom_ft))
       << ", 0.5 center noenhanced font ',9'\n";
  }
  gp << "set yrange [-0.2:1.2]\nset ytics ('R/N' 0, 'P_{rot}' 1)\n"
     << "plot " << file << " using 1:6 with steps lw 1.5 lc rgb 'black' notitle\n"
     << "unset multiplot\n";
  RunGnuplot(gp.str(), path, "", image);
}

std::string GnuplotSvg(const std::string& script) {
  const std::string target =
      (std::filesystem::temp_directory_path() /
       ("drillkit-plot-" + std::to_string(reinterpret_cast<std::uintptr_t>(&script)) + ".svg"))
          .string();
  const ScratchFile svg_file(target);
  RunGnuplot(script, target, svg_file.path(), svg_file.path());
  std::string svg = ReadWhole(svg_file.path());
  const auto start = svg.find("<svg");
  if (start == std::string::npos) throw Error("gnuplot drew no SVG for a plot");
  return svg.substr(start);
}

std::string DataBlock(const std::string& name, const std::vector<std::pair<double, double>>& xy) {
  std::ostringstream out;
  out << std::setprecision(8) << "$" << name << " << EOD\n";
  for (const auto& [x, y] : xy) out << x << ' ' << y << '\n';
  out << "EOD\n";
  return out.str();
}

std::string ValidationOverlaySvg(const std::string& path, const std::string& title) {
  // Each point of the eight curves (recorded and simulated, four channels) in order, by one
  // pass over the file: two passes, one to count a curve's points and one to keep every
  // k-th, hold only the points drawn however long the log.
  const auto each_point = [&](const auto& visit) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "", "cannot open the validation series");
    CsvReader csv(in, path);
    std::vector<std::string> cells;
    if (!csv.Next(cells) || cells.size() < 11 || cells[0] != "time_s" || cells[1] != "depth_ft" ||
        cells[2] != "rock" || cells[3] != "recorded_feed_psi") {
      throw InputError(
          path, "header",
          "expected a drillkit validate series (time_s,depth_ft,rock,recorded_feed_psi,...)");
    }
    const auto number = [&](std::size_t column) {
      const std::optional<double> value = acquisition::ParseDecimal(cells[column], false);
      if (!value) {
        throw InputError(
            path, "line " + std::to_string(csv.line()) + ", column " + std::to_string(column + 1),
            "expected a number, got \"" + cells[column] + "\"");
      }
      return *value;
    };
    while (csv.Next(cells)) {
      if (cells.size() != 11) {
        throw InputError(path, "line " + std::to_string(csv.line()),
                         "expected 11 cells as in the header, got " + std::to_string(cells.size()));
      }
      const double t = number(0);
      for (std::size_t curve = 0; curve < 8; ++curve) {  // recorded c is 2c, simulated 2c + 1
        if (!cells[3 + curve].empty()) visit(curve, t, number(3 + curve));
      }
    }
  };
  std::vector<std::size_t> points(8, 0);
  each_point([&](std::size_t curve, double, double) { ++points[curve]; });
  // At most about 3000 points a curve: the figure's width cannot show more.
  std::vector<std::size_t> seen(8, 0);
  std::vector<std::vector<std::pair<double, double>>> recorded(4), simulated(4);
  each_point([&](std::size_t curve, double t, double value) {
    const std::size_t every = std::max<std::size_t>(1, points[curve] / 3000);
    if (seen[curve]++ % every != 0) return;
    (curve % 2 == 0 ? recorded : simulated)[curve / 2].emplace_back(t, value);
  });
  const char* names[] = {"feed W (psi)", "rotation P_rot (psi)", "rotary speed N (rev/min)",
                         "R (ft/hr)"};
  std::string script = "set terminal svg size 900,1000 dynamic font 'Sans,11'\nset grid\n";
  for (int c = 0; c < 4; ++c) {
    script += DataBlock("r" + std::to_string(c), recorded[static_cast<std::size_t>(c)]) +
              DataBlock("s" + std::to_string(c), simulated[static_cast<std::size_t>(c)]);
  }
  script += "set multiplot layout 4,1 title " + Quoted(title) + " noenhanced\n";
  for (int c = 0; c < 4; ++c) {
    script += std::string("set ylabel '") + names[c] + "' noenhanced\n" +
              (c == 3 ? "set xlabel 't (s)'\n" : "") + "plot $r" + std::to_string(c) +
              " with lines lc rgb '#1f4e9a' title 'log', $s" + std::to_string(c) +
              " with lines lc rgb '#a0301e' title 'simulated'\n";
  }
  script += "unset multiplot\n";
  return GnuplotSvg(script);
}

}  // namespace drillkit::cli
