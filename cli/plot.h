#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/output_set.h"
#include "sim/simulation.h"

namespace drillkit::cli {

// Throws drillkit::InputError unless `path` ends in .svg or .png, so a bad plot name fails
// before any work is done.
void CheckPlotPath(const std::string& path);

// Draws the thesis-style figure of a run (figs. 8.3-8.6): feed pressure, rotation pressure,
// R/N and mode against depth, the layers shaded and named (the model's display names), with
// gnuplot; SVG or PNG by the extension. Written into `outputs`, to appear with the rest of
// the command's outputs when they are committed.
void PlotRun(const sim::SimulationResult& result,
             const sim::Scenario& scenario,
             const model::DrillModel& model,
             const std::string& path,
             OutputSet& outputs);

// A gnuplot datablock `$name` of x y rows, for scripts that carry their data inline.
std::string DataBlock(const std::string& name, const std::vector<std::pair<double, double>>& xy);

// Runs a gnuplot script that writes an SVG to its standard output (data inline as
// datablocks) and returns the SVG; throws drillkit::Error with gnuplot's first line of
// complaint when it fails, or when gnuplot is not installed, and an InputError when its
// image is cut short.
std::string GnuplotSvg(const std::string& script);

// The four-panel overlay of a `drillkit validate` series (LOG.validation.csv): feed and
// rotation pressure, rotary speed and R, log against simulation, against time (figures
// 8.1-8.2), titled `title`. Throws drillkit::InputError naming the file when it is not such a
// series.
std::string ValidationOverlaySvg(const std::string& csv_path, const std::string& title);

}  // namespace drillkit::cli
