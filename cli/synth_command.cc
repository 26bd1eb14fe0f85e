#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"
#include "core/output_set.h"
#include "core/version.h"
#include "model/model_file.h"
#include "pipeline/synth_recording.h"
#include "sim/protocol.h"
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
};

nlohmann::json TruthJson(const SynthOptions& o,
                         const sim::Protocol& protocol,
                         const sim::SynthTruth& truth,
                         const std::string& recording) {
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
      {"strata", o.strata_path},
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

void RunSynth(const SynthOptions& o) {
  const model::DrillModel model = ReadModelInFeedPressure(o.model_path, "the synth");
  const model::Strata strata = model::ReadStrataFile(o.strata_path);
  const sim::Protocol protocol = sim::ReadProtocolFile(o.protocol_path);
  for (const model::Layer& layer : strata.layers()) {
    if (!model.rocks.contains(layer.rock_id)) {
      throw InputError(o.strata_path, "layers",
                       "unknown rock id \"" + layer.rock_id + "\" (the model has no such rock)");
    }
  }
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
  const nlohmann::json document = TruthJson(o, protocol, truth, o.output_path);
  outputs.Write(truth_path.string(), [&](std::ostream& out) { out << document.dump(2) << '\n'; });
  outputs.Commit();
  std::cout << "Wrote " << o.output_path << " (" << acquisition::ChannelCount(options.layout)
            << " channels, " << Fixed(protocol.sample_rate_hz, 0) << " Hz, "
            << Fixed(truth.duration_s, 1) << " s, " << truth.states.size() << " states, "
            << truth.rod_changes.size() << " rod changes, " << Fixed(protocol.start_depth_ft, 1)
            << " -> " << Fixed(truth.end_depth_ft, 1) << " ft)\n"
            << "Wrote " << acquisition::SidecarMapPath(o.output_path) << " and "
            << truth_path.string() << "\n";
  for (const std::string& skipped : truth.skipped) std::cout << "Skipped " << skipped << "\n";
}

}  // namespace

void AddSynthCommand(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* synth = app.add_subcommand(
      "synth",
      "Write a synthetic field-test recording with known truth (plant driven by a protocol)");
  synth->add_option("--model", o->model_path, "Model file (drillkit.model/1)")->required();
  synth->add_option("--strata", o->strata_path, "Strata file (drillkit.strata/1)")->required();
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
