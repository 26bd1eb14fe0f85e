#include "cli/plot.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
             const std::string& path) {
  CheckPlotPath(path);
  const std::filesystem::path target(path);
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string stem = ".";
  stem.append(target.filename().string()).append(".").append(std::to_string(::getpid()));
  const std::filesystem::path data = folder / (stem + ".dat");
  const std::filesystem::path script = folder / (stem + ".gp");
  const std::filesystem::path image = folder / (stem + Extension(path));
  const auto cleanup = [&] {
    std::error_code ignored;
    std::filesystem::remove(data, ignored);
    std::filesystem::remove(script, ignored);
    std::filesystem::remove(image, ignored);
  };

  {
    std::ofstream out(data);
    out << std::setprecision(7);
    for (const sim::Sample& s : result.samples) {
      out << s.depth_ft << ' ' << s.feed_psi << ' ' << s.feed_demand_psi << ' ' << s.rot_psi << ' '
          << s.rn_in_per_rev << ' ' << (s.mode == sim::Mode::kRotationPressure ? 1 : 0) << ' '
          << s.rpm << '\n';
    }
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
  gp << "set output " << Quoted(image.string()) << "\n"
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
  const std::string file = Quoted(data.string());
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
  {
    std::ofstream out(script);
    out << gp.str();
  }
  const std::string command = "gnuplot " + Quoted(script.string()) + " 2>&1";
  std::string output;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = ::pclose(pipe);
    if (status != 0 || !std::filesystem::exists(image)) {
      cleanup();
      throw Error("gnuplot failed to draw " + path + ": " + output.substr(0, output.find('\n')));
    }
  } else {
    cleanup();
    throw Error("cannot run gnuplot (install the gnuplot-nox package)");
  }
  std::error_code error;
  std::filesystem::rename(image, target, error);
  cleanup();
  if (error) throw InputError(path, "", "cannot move the finished plot into place");
}

std::string GnuplotSvg(const std::string& script) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("drillkit-plot-" + std::to_string(::getpid()) + "-" +
       std::to_string(reinterpret_cast<std::uintptr_t>(&script)) + ".gp");
  {
    std::ofstream out(path);
    out << script;
  }
  const std::string errors = path.string() + ".err";
  const std::string command = "gnuplot " + Quoted(path.string()) + " 2>" + Quoted(errors);
  std::string svg;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    std::filesystem::remove(path);
    throw Error("cannot run gnuplot (install the gnuplot-nox package)");
  }
  char buffer[4096];
  std::size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) svg.append(buffer, got);
  const int status = ::pclose(pipe);
  std::string complaint;
  std::getline(std::ifstream(errors) >> std::ws, complaint);
  std::filesystem::remove(path);
  std::filesystem::remove(errors);
  const auto start = svg.find("<svg");
  if (status != 0 || start == std::string::npos) {
    throw Error("gnuplot failed to draw a plot: " + complaint);
  }
  return svg.substr(start);
}

std::string DataBlock(const std::string& name, const std::vector<std::pair<double, double>>& xy) {
  std::ostringstream out;
  out << std::setprecision(8) << "$" << name << " << EOD\n";
  for (const auto& [x, y] : xy) out << x << ' ' << y << '\n';
  out << "EOD\n";
  return out.str();
}

std::string ValidationOverlaySvg(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the validation series");
  std::string header;
  std::getline(in, header);
  if (header.rfind("time_s,depth_ft,rock,recorded_feed_psi", 0) != 0) {
    throw InputError(
        path, "header",
        "expected a drillkit validate series (time_s,depth_ft,rock,recorded_feed_psi,...)");
  }
  std::vector<std::vector<std::pair<double, double>>> recorded(4), simulated(4);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    cells.resize(11);
    const double t = std::stod(cells[0]);
    for (int c = 0; c < 4; ++c) {
      const std::string& a = cells[static_cast<std::size_t>(3 + 2 * c)];
      const std::string& b = cells[static_cast<std::size_t>(4 + 2 * c)];
      if (!a.empty()) recorded[static_cast<std::size_t>(c)].emplace_back(t, std::stod(a));
      if (!b.empty()) simulated[static_cast<std::size_t>(c)].emplace_back(t, std::stod(b));
    }
  }
  // At most about 3000 points a curve: the figure's width cannot show more.
  for (auto* series : {&recorded, &simulated}) {
    for (auto& curve : *series) {
      const std::size_t every = std::max<std::size_t>(1, curve.size() / 3000);
      std::vector<std::pair<double, double>> thin;
      for (std::size_t k = 0; k < curve.size(); k += every) thin.push_back(curve[k]);
      curve = std::move(thin);
    }
  }
  const char* names[] = {"feed W (psi)", "rotation P_rot (psi)", "rotary speed N (rev/min)",
                         "R (ft/hr)"};
  std::string script = "set terminal svg size 900,1000 dynamic font 'Sans,11'\nset grid\n";
  for (int c = 0; c < 4; ++c) {
    script += DataBlock("r" + std::to_string(c), recorded[static_cast<std::size_t>(c)]) +
              DataBlock("s" + std::to_string(c), simulated[static_cast<std::size_t>(c)]);
  }
  script += "set multiplot layout 4,1 title '" + std::filesystem::path(path).filename().string() +
            "' noenhanced\n";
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
