#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"
#include "core/output_set.h"
#include "core/standard_io.h"
#include "model/strata.h"
#include "pipeline/recognize.h"

namespace drillkit::cli {
namespace {

struct RecognizeOptions {
  std::vector<std::string> logs;
  std::string map_path;
  std::string model_path;
  std::string output_path;
  std::string table_path;
  std::string prior_path;
  pipeline::ObservingSettings interval;
  regression::RecognitionSettings settings;
};

void RunRecognize(const RecognizeOptions& o) {
  const model::DrillModel model = ReadModelInFeedPressure(o.model_path, "recognition");
  regression::RecognitionSettings settings = o.settings;
  settings.interval_ft = o.interval.interval_ft;
  if (!o.prior_path.empty()) settings.strata_prior = model::ReadStrataFile(o.prior_path);
  const pipeline::RecognizedLogs recognized =
      pipeline::RecognizeLogs(model, o.logs, o.map_path, settings);
  PrintMessages(recognized.messages);
  const regression::Recognition& r = recognized.recognition;
  for (const std::string& note : r.notes) std::cout << "Note: " << note << "\n";
  int unknown_layers = 0;
  for (const regression::RecognizedLayer& layer : r.layers) {
    std::cout << Fixed(layer.top_ft, 2) << " - " << Fixed(layer.bottom_ft, 2) << " ft  "
              << layer.rock << "  (confidence " << Fixed(layer.confidence, 3) << ", "
              << layer.intervals << " intervals)\n";
    if (layer.rock == regression::kUnknownRock) ++unknown_layers;
  }
  OutputSet outputs;
  const std::string description =
      "recognised by drillkit from " + std::to_string(o.logs.size()) + " log(s) against " +
      o.model_path + ", " + o.interval.interval_text + " intervals" +
      (o.prior_path.empty() ? "" : ", the prior column " + o.prior_path);
  const nlohmann::json strata = pipeline::RecognizedStrataJson(r, description);
  outputs.Write(o.output_path, [&](std::ostream& out) { out << strata.dump(2) << '\n'; });
  if (!o.table_path.empty()) {
    outputs.Write(o.table_path,
                  [&](std::ostream& out) { pipeline::WriteRecognitionCsv(r, model, out); });
  }
  outputs.Commit();
  std::cout << "Wrote " << DisplayPath(o.output_path) << " (" << r.layers.size() << " layers";
  if (unknown_layers > 0) std::cout << ", " << unknown_layers << " of a rock the model lacks";
  std::cout << ")\n";
  if (!o.table_path.empty()) {
    std::cout << "Wrote " << DisplayPath(o.table_path) << " (" << r.intervals.size()
              << " intervals)\n";
  }
}

}  // namespace

void AddRecognizeCommand(CLI::App& app) {
  auto o = std::make_shared<RecognizeOptions>();
  CLI::App* command = app.add_subcommand(
      "recognize",
      "Recognise the rock column of a hole from its logs and the model's fitted laws (a hidden "
      "Markov model over depth), as drillkit.strata/1");
  command
      ->add_option("logs", o->logs,
                   "Time-indexed logs of one hole, or of neighbouring holes "
                   "on one bench (their evidence pooled per interval)")
      ->required();
  command->add_option("--channels", o->map_path, "Channel map for every LOG; default each sidecar");
  command->add_option("--model", o->model_path, "Model file (drillkit.model/1)")->required();
  command->add_option("-o,--output", o->output_path, "Strata file to write (drillkit.strata/1)")
      ->required();
  command->add_option("--table", o->table_path,
                      "Per-interval CSV: means, posteriors, specific energy, drillability");
  command
      ->add_option_function<std::vector<std::string>>(
          "--interval",
          [o](const std::vector<std::string>& tokens) {
            const std::string problem = ParseInterval(tokens, o->interval);
            if (!problem.empty()) throw CLI::ValidationError("--interval", problem);
          },
          "Depth interval, a length and its unit (0.25 m; ft when none)")
      ->expected(1, 2)
      ->default_str("1 ft");
  command
      ->add_option("--mean-layer-ft", o->settings.mean_layer_ft,
                   "Layer-thickness prior: the mean thickness of a layer")
      ->check(Positive())
      ->capture_default_str();
  command
      ->add_option("--unknown-z", o->settings.unknown_z,
                   "A law missing an interval by this many residual standard deviations "
                   "explains it no better than a rock the model lacks")
      ->check(Positive())
      ->capture_default_str();
  command
      ->add_option("--default-sd", o->settings.spreads.default_sd_ln,
                   "ln residual spread of a law whose model gives none")
      ->check(Positive())
      ->capture_default_str();
  command->add_option("--strata-prior", o->prior_path,
                      "The neighbouring holes' column (drillkit.strata/1, as recognize over a "
                      "bench writes it with each interface's top_sd_ft) as a prior");
  command
      ->add_option("--prior-doubt", o->settings.prior_doubt,
                   "Share of the prior given to every rock alike (the prior column may be wrong)")
      ->check(CLI::Range(0.001, 1.0))
      ->capture_default_str();
  command
      ->add_option("--prior-interface-sd", o->settings.prior_interface_sd_ft,
                   "Least spread of a prior interface, in ft: a neighbour's interface is not "
                   "this hole's")
      ->check(Positive())
      ->capture_default_str();
  command->callback([o] { RunRecognize(*o); });
}

}  // namespace drillkit::cli
