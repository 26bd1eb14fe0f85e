#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"
#include "core/output_set.h"
#include "core/version.h"
#include "model/model_file.h"
#include "pipeline/synth_recording.h"
#include "sim/protocol.h"
#include "sim/random_strata.h"
#include "sim/synth.h"

namespace drillkit::cli {
namespace {

struct SynthOptions {
  std::string model_path;
  std::string strata_path;
  std::string protocol_path;
  std::string output_path;
  std::string layout = "field";
  std::uint64_t seed = 1;
  double deck_height_ft = 3.0;
  std::optional<std::uint64_t> random_strata_seed;
  double k_scale = 1.0;
  sim::RandomColumnSettings column;
};

nlohmann::json TruthJson(const SynthOptions& o,
                         const sim::Protocol& protocol,
                         const sim::SynthTruth& truth,
                         const std::string& recording,
                         const std::string& strata) {
  nlohmann::json states = nlohmann::json::array();
  for (const sim::StateTruth& s : truth.states) {
    states.push_back({{"test", s.test},
                      {"kind", sim::TestKindName(s.kind)},
                      {"stepped", s.kind == sim::ProtocolTest::Kind::kSpeedSteps ||
                                          s.kind == sim::ProtocolTest::Kind::kRotaryStepsInAir
                                      ? "speed"
                                      : "feed"},
                      {"rock", s.rock},
                      {"start_s", s.start_s},
                      {"end_s", s.end_s},
                      {"bit_on_rock", s.bit_on_rock},
                      {"feed_setpoint_psi", s.feed_setpoint_psi},
                      {"rpm_setpoint", s.rpm_setpoint},
                      {"steady",
                       {{"feed_psi", s.feed_psi},
                        {"rpm", s.rpm},
                        {"rot_psi", s.rot_psi},
                        {"dist_psi", s.dist_psi},
                        {"rate_ft_per_hr", s.rate_ft_per_hr},
                        {"depth_ft", s.depth_ft}}}});
  }
  nlohmann::json rods = nlohmann::json::array();
  for (const sim::RodChangeTruth& r : truth.rod_changes) {
    rods.push_back({{"start_s", r.start_s},
                    {"end_s", r.end_s},
                    {"hole_depth_ft", r.hole_depth_ft},
                    {"rods_after", r.rods_after}});
  }
  nlohmann::json dead = nlohmann::json::array();
  if (protocol.bailing_air_dies_at_s >= 0.0 && protocol.bailing_air_dies_at_s < truth.duration_s) {
    dead.push_back({{"channel", "bailing_air_pressure"},
                    {"start_s", protocol.bailing_air_dies_at_s},
                    {"end_s", truth.duration_s}});
  }
  return {
      {"schema", "drillkit.truth/1"},
      {"recording", std::filesystem::path(recording).filename().string()},
      {"model", o.model_path},
      {"strata", strata},
      {"protocol", o.protocol_path},
      {"seed", o.seed},
      {"layout", o.layout},
      {"drillkit_version", kVersion},
      {"sample_rate_hz", protocol.sample_rate_hz},
      {"duration_s", truth.duration_s},
      {"start_depth_ft", protocol.start_depth_ft},
      {"end_depth_ft", truth.end_depth_ft},
      {"initial_rods", truth.initial_rods},
      {"deck_height_ft", truth.deck_height_ft},
      {"states", states},
      {"skipped", truth.skipped},
      {"rod_changes", rods},
      {"dead_spans", dead},
      {"not_thesis_models",
       {"vibration channels: Gaussian noise through a 4th-order 15 Hz high-pass, scaled with "
        "W and N (the thesis left vibration open)",
        "bailing air pressure: a level with noise, halved off bottom; its dying is section 4.2's",
        "head position ripple: 0.02 ft at three times the rotary frequency (bit bounce, 5.1)",
        "transducer noise levels, ranges and the rod-change and lift motions of the head",
        "the set-point channels record the set-points exactly"}}};
}

// What the plant drills, and the column the truth names: the strata file's, or a random
// column's (its plant rocks varied per layer, its truth written beside the recording).
struct SynthColumn {
  model::DrillModel plant_model;
  model::Strata plant_strata;
  std::optional<model::Strata> truth;
};

SynthColumn ReadColumn(const SynthOptions& o, const sim::Protocol& protocol) {
  model::DrillModel model = ReadModelInFeedPressure(o.model_path, "the synth");
  for (auto& [id, rock] : model.rocks) rock.penetration_rate.K *= o.k_scale;
  if (o.random_strata_seed) {
    sim::RandomColumnSettings settings = o.column;
    settings.seed = *o.random_strata_seed;
    settings.top_ft = protocol.start_depth_ft;
    sim::RandomColumn column = sim::DrawRandomColumn(model, settings);
    return {std::move(column.plant_model), std::move(column.plant_strata), std::move(column.truth)};
  }
  model::Strata strata = model::ReadStrataFile(o.strata_path);
  for (const model::Layer& layer : strata.layers()) {
    if (!model.rocks.contains(layer.rock_id)) {
      throw InputError(o.strata_path, "layers",
                       "unknown rock id \"" + layer.rock_id + "\" (the model has no such rock)");
    }
  }
  return {model, std::move(strata), std::nullopt};
}

void RunSynth(const SynthOptions& o) {
  if (o.random_strata_seed.has_value() == !o.strata_path.empty()) {
    throw CLI::ValidationError("--strata",
                               "synth needs one of --strata FILE and --random-strata SEED");
  }
  sim::Protocol protocol = sim::ReadProtocolFile(o.protocol_path);
  const SynthColumn column = ReadColumn(o, protocol);
  // A random column is drilled to its bottom unless the protocol says where to stop.
  if (column.truth && protocol.end_depth_ft < 0.0) {
    protocol.end_depth_ft = column.truth->bottom_ft();
  }
  const model::DrillModel& model = column.plant_model;
  const model::Strata& strata = column.plant_strata;
  pipeline::SynthRecordingOptions options;
  options.layout =
      o.layout == "full" ? acquisition::FieldLayout::kFull : acquisition::FieldLayout::kField;
  options.seed = o.seed;
  options.deck_height_ft = o.deck_height_ft;
  OutputSet outputs;
  const pipeline::SynthRecording recording =
      pipeline::WriteSyntheticRecording(model, strata, protocol, options, o.output_path, &outputs);
  const sim::SynthTruth& truth = recording.truth;
  const std::string map = acquisition::ChannelMapText(recording.map);
  outputs.Write(acquisition::SidecarMapPath(o.output_path), [&](std::ostream& out) { out << map; });
  std::filesystem::path truth_path(o.output_path);
  truth_path.replace_extension(".truth.json");
  std::filesystem::path strata_path(o.output_path);
  strata_path.replace_extension(".strata.json");
  const nlohmann::json document =
      TruthJson(o, protocol, truth, o.output_path,
                column.truth ? strata_path.filename().string() : o.strata_path);
  outputs.Write(truth_path.string(), [&](std::ostream& out) { out << document.dump(2) << '\n'; });
  if (column.truth) {
    const nlohmann::json strata_document = model::StrataToJson(*column.truth);
    outputs.Write(strata_path.string(),
                  [&](std::ostream& out) { out << strata_document.dump(2) << '\n'; });
  }
  outputs.Commit();
  std::cout << "Wrote " << o.output_path << " (" << acquisition::ChannelCount(options.layout)
            << " channels, " << Fixed(protocol.sample_rate_hz, 0) << " Hz, "
            << Fixed(truth.duration_s, 1) << " s, " << truth.states.size() << " states, "
            << truth.rod_changes.size() << " rod changes, " << Fixed(protocol.start_depth_ft, 1)
            << " -> " << Fixed(truth.end_depth_ft, 1) << " ft)\n"
            << "Wrote " << acquisition::SidecarMapPath(o.output_path) << " and "
            << truth_path.string() << "\n";
  if (column.truth) {
    std::cout << "Wrote " << strata_path.string()
              << " (the random column: " << column.truth->layers().size() << " layers, "
              << Fixed(column.truth->top_ft(), 2) << " -> " << Fixed(column.truth->bottom_ft(), 2)
              << " ft)\n";
  }
  for (const std::string& skipped : truth.skipped) std::cout << "Skipped " << skipped << "\n";
}

}  // namespace

void AddSynthCommand(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* synth = app.add_subcommand(
      "synth",
      "Write a synthetic field-test recording with known truth (plant driven by a protocol)");
  synth->add_option("--model", o->model_path, "Model file (drillkit.model/1)")->required();
  auto* strata = synth->add_option("--strata", o->strata_path, "Strata file (drillkit.strata/1)");
  auto* random =
      synth->add_option("--random-strata", o->random_strata_seed,
                        "Drill a random column of this seed instead of --strata: 3-8 layers of "
                        "0.3-10 ft, rocks drawn from the model, varied per layer; written beside "
                        "the recording as .strata.json");
  strata->excludes(random);
  synth
      ->add_option("--k-scale", o->k_scale,
                   "Every rock's K times this: a worn bit drills slower (a sequence of holes "
                   "at 0.99, 0.98, ... is a bit losing 1 % a hole)")
      ->check(Positive());
  synth->add_option("--foreign-share", o->column.foreign_share,
                    "With --random-strata: the chance that one layer is a rock the model lacks");
  synth->add_option(
      "--layer-sd", o->column.layer_sd_ln,
      "With --random-strata: ln-unit spread of each layer's K and a about its rock's");
  synth->add_option("--protocol", o->protocol_path, "Protocol file (drillkit.protocol/1)")
      ->required();
  synth
      ->add_option("-o,--output", o->output_path,
                   "Recording to write: .flac (field layout), .w64, .rf64, .caf or .wav")
      ->required();
  synth
      ->add_option("--layout", o->layout,
                   "field (8 channels, as recorded at Delta Mine) or full (16)")
      ->check(CLI::IsMember({"field", "full"}));
  synth->add_option("--seed", o->seed, "Random seed of noise and vibration");
  synth->add_option("--deck-height-ft", o->deck_height_ft,
                    "Bit height above the collar with the head at the top and one rod");
  synth->callback([o] { RunSynth(*o); });
}

}  // namespace drillkit::cli
