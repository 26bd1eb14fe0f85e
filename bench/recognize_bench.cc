// Rock recognition's accuracy on random columns (docs/recognition.md): each column drawn,
// drilled by the synth, recorded, read back through the signal chain and recognised at 1 ft
// and at 0.25 ft, then scored against its truth.
//
//   recognize_bench [COLUMNS] [MODEL]
//
// COLUMNS defaults to 50 (seeds 1 to COLUMNS), MODEL to the shipped Delta Mine model. Also
// scores the columns with a neighbour's column as the strata prior (the truth, each interface
// moved by 0.3 ft sd), and the model without Sandy Shale, whose laws lie within 1.3 % of Lawson
// Shale's at the drilling point (docs/recognition.md says why that pair cannot be told apart).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "model/model_file.h"
#include "pipeline/recognize.h"
#include "regression/recognition_score.h"

namespace {

using drillkit::regression::RecognitionScore;

void Print(const char* what, double interval_ft, const RecognitionScore& s) {
  std::printf(
      "%-34s %5.2f ft  interfaces %3d/%3d %5.1f %%  depth right %5.1f %%  unknown flagged "
      "%5.1f %% of %.1f ft\n",
      what, interval_ft, s.interfaces_found, s.interfaces,
      100.0 * s.interfaces_found / s.interfaces, 100.0 * s.depth_right_ft / s.depth_ft,
      s.foreign_depth_ft > 0.0 ? 100.0 * s.foreign_flagged_ft / s.foreign_depth_ft : 0.0,
      s.foreign_depth_ft);
  std::printf("  reliability (posterior of the rock given: intervals, mean given, share right):\n");
  for (std::size_t b = 0; b < s.given.size(); ++b) {
    if (s.given[b] == 0) continue;
    std::printf("    [%.1f, %.1f)  %5d  %.3f  %.3f\n", 0.1 * b, 0.1 * (b + 1), s.given[b],
                s.probability_sum[b] / s.given[b], static_cast<double>(s.right[b]) / s.given[b]);
  }
}

void Score(const char* what,
           const drillkit::model::DrillModel& model,
           int columns,
           bool with_prior) {
  drillkit::sim::Protocol protocol;
  protocol.sample_rate_hz = 100.0;
  protocol.start_depth_ft = 1.0;
  const std::string path =
      (std::filesystem::temp_directory_path() / "drillkit-recognize-bench.flac").string();
  RecognitionScore coarse, fine;
  for (int c = 1; c <= columns; ++c) {
    drillkit::sim::RandomColumnSettings column;
    column.seed = static_cast<std::uint64_t>(c);
    const drillkit::pipeline::SynthesizedColumn drawn =
        drillkit::pipeline::SynthesizeRandomColumn(model, column, protocol, path);
    for (const double interval_ft : {1.0, 0.25}) {
      drillkit::regression::RecognitionSettings settings;
      settings.interval_ft = interval_ft;
      if (with_prior) {
        settings.strata_prior =
            drillkit::sim::NeighbourColumn(drawn.truth, 0.3, static_cast<std::uint64_t>(c) + 1000);
      }
      const auto recognition =
          drillkit::regression::RecognizeRock(model, {drawn.samples}, settings);
      (interval_ft == 1.0 ? coarse : fine)
          .Add(drillkit::regression::ScoreRecognition(recognition, drawn.truth, interval_ft));
    }
  }
  std::filesystem::remove(path);
  Print(what, 1.0, coarse);
  Print(what, 0.25, fine);
}

}  // namespace

int main(int argc, char** argv) {
  const int columns = argc > 1 ? std::stoi(argv[1]) : 50;
  const std::string model_path =
      argc > 2 ? argv[2] : DRILLKIT_SOURCE_DIR "/samples/models/delta-mine-1990.json";
  drillkit::model::DrillModel model = drillkit::model::ReadModelFile(model_path);
  // The spread a fit to such logs gives its laws: the columns' layer-to-layer spread (a
  // transcribed model carries none, and recognition would assume its default).
  const double layer_sd_ln = drillkit::sim::RandomColumnSettings{}.layer_sd_ln;
  for (auto& [id, rock] : model.rocks) {
    rock.penetration_rate.fit.residual_sd_ln = layer_sd_ln;
    if (rock.disturbance_pressure) rock.disturbance_pressure->fit.residual_sd_ln = layer_sd_ln;
  }
  std::printf(
      "%d random columns (seeds 1-%d), 3-8 layers of 0.3-10 ft, layer spread 0.05 ln, "
      "a rock the model lacks in 30 %% of them; drilled at 1200 psi, 80 rev/min; the laws' "
      "spread 0.05 ln\n",
      columns, columns);
  Score("the model's rocks", model, columns, false);
  Score("with a neighbour's column as prior", model, columns, true);
  if (model.rocks.erase("sandy_shale") == 1) Score("without sandy_shale", model, columns, false);
  return 0;
}
