#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/units.h"
#include "pipeline/observe_logs.h"

namespace drillkit::cli {

// Each adds one group of subcommands to the `drillkit` application. A subcommand's callback
// does the work; it throws drillkit::Error subclasses, which main() maps to exit codes.
void AddModelCommands(CLI::App& app);
void AddStrataCommands(CLI::App& app);
void AddSimulateCommand(CLI::App& app);
void AddSynthCommand(CLI::App& app);
void AddInspectCommand(CLI::App& app);
void AddMapCommands(CLI::App& app);
void AddFilterInfoCommand(CLI::App& app);
void AddDeriveCommand(CLI::App& app);
void AddObserveCommand(CLI::App& app);
void AddSpectrumCommand(CLI::App& app);
void AddFitCommand(CLI::App& app);
void AddValidateCommand(CLI::App& app);
void AddBatchCommands(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddMarginsCommand(CLI::App& app);
void AddTuneCommand(CLI::App& app);
void AddRecognizeCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);

// An option check: a finite number above zero, its message one short line.
CLI::Validator Positive();

void AddObservingOptions(CLI::App& command, pipeline::ObservingSettings& choice);
// "0.25 m", "0.25m", "3" (ft) into `choice`: the problem, or "" when the interval is good.
std::string ParseInterval(const std::vector<std::string>& tokens,
                          pipeline::ObservingSettings& choice);
// --units drillkit|si: the units a command's CSVs are written in (core/units.h).
void AddUnitsOption(CLI::App& command, UnitSystem& units);

// The model file at `path` with its laws in feed pressure for `task` (model::InFeedPressure),
// saying on stderr when a weight-on-bit model is run through its rig hydraulics.
model::DrillModel ReadModelInFeedPressure(const std::string& path, const std::string& task);

// A library stage's messages on stdout, one a line.
void PrintMessages(const std::vector<std::string>& messages);

// The friction line of the model at `path` (empty path: none), named by the path.
std::optional<pipeline::KnownFriction> FrictionOfModel(const std::string& path);

}  // namespace drillkit::cli
