// Ingest of a long field recording: read, calibrate and rebuild hole depth with drillkit's
// RecordingReader (and, in a third row, also watch every channel's health), against
// libsndfile decoding the same file alone (the limit). Each measurement runs in its own child
// process so its peak memory is its own; the three take turns for `rounds` rounds, and each
// row is its best wall time (and its largest peak): a busy moment of the VM then falls on no
// one row. Usage: ingest_bench [hours=2] [workdir=/tmp] [rounds=5]
#include <sndfile.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "acquisition/recording.h"
#include "bench/bench_support.h"
#include "bench/long_log.h"
#include "model/model_file.h"
#include "pipeline/synth_recording.h"

namespace {

using drillkit::bench::InChild;
using drillkit::bench::Measurement;

void PlainDecode(const std::string& path) {
  SF_INFO info{};
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  std::vector<double> block(16384 * static_cast<std::size_t>(info.channels));
  double sum = 0.0;
  sf_count_t got;
  while ((got = sf_readf_double(file, block.data(), 16384)) > 0) sum += block[0];
  sf_close(file);
  if (sum == 12345.678) std::puts("");
}

void DrillkitIngest(const std::string& path, bool watch_health) {
  const auto map_path = drillkit::acquisition::SidecarMapPath(path);
  const auto map = drillkit::acquisition::ReadChannelMap(map_path);
  drillkit::acquisition::ReaderOptions options;
  options.watch_health = watch_health;
  drillkit::acquisition::RecordingReader reader(path, map, map_path, {}, "ingest", options);
  drillkit::acquisition::Block block;
  double deepest = 0.0;
  while (reader.Next(block)) deepest = std::max(deepest, block.hole_depth_ft.back());
  if (deepest < 1.0) std::abort();
}

}  // namespace

int main(int argc, char** argv) {
  const double hours = argc > 1 ? std::atof(argv[1]) : 2.0;
  const std::string workdir = argc > 2 ? argv[2] : "/tmp";
  const int rounds = argc > 3 ? std::max(1, std::atoi(argv[3])) : 5;
  const auto model = drillkit::model::ReadModelFile(std::string(DRILLKIT_SOURCE_DIR) +
                                                    "/samples/models/delta-mine-1990.json");
  const drillkit::model::Strata strata = drillkit::bench::LongHoleStrata();
  std::printf(
      "ingest_bench: %.2f h of a 1 kHz field recording (synth), %d hardware threads, best of %d "
      "rounds\n",
      hours, static_cast<int>(std::thread::hardware_concurrency()), rounds);
  std::printf("%-22s %8s %12s %10s %14s %10s\n", "recording", "channels", "size (MB)", "wall (s)",
              "samples/s", "peak (MB)");
  struct Case {
    std::string name;
    drillkit::acquisition::FieldLayout layout;
  };
  for (const Case& c : {Case{"ingest.w64", drillkit::acquisition::FieldLayout::kFull},
                        Case{"ingest.flac", drillkit::acquisition::FieldLayout::kField}}) {
    const std::string path = (std::filesystem::path(workdir) / c.name).string();
    drillkit::pipeline::SynthRecordingOptions options;
    options.layout = c.layout;
    const auto recording = drillkit::pipeline::WriteSyntheticRecording(
        model, strata, drillkit::bench::LongProtocol(hours), options, path);
    drillkit::acquisition::WriteChannelMap(drillkit::acquisition::SidecarMapPath(path),
                                           recording.map);
    const double frames = recording.truth.duration_s * 1000.0;
    const int channels = drillkit::acquisition::ChannelCount(c.layout);
    const double samples = frames * channels;
    const double size_mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    Measurement plain{1e300, 0.0}, ours{1e300, 0.0}, watched{1e300, 0.0};
    const auto keep_best = [](Measurement& best, const Measurement& run) {
      best.wall_s = std::min(best.wall_s, run.wall_s);
      best.peak_mb = std::max(best.peak_mb, run.peak_mb);
    };
    for (int round = 0; round < rounds; ++round) {
      keep_best(plain, InChild([&] { PlainDecode(path); }));
      keep_best(ours, InChild([&] { DrillkitIngest(path, false); }));
      keep_best(watched, InChild([&] { DrillkitIngest(path, true); }));
    }
    std::printf("%-22s %8d %12.1f %10.3f %14.3g %10.1f   libsndfile decode alone\n", c.name.c_str(),
                channels, size_mb, plain.wall_s, samples / plain.wall_s, plain.peak_mb);
    std::printf(
        "%-22s %8d %12.1f %10.3f %14.3g %10.1f   read, calibrate, rebuild depth: %.2fx the "
        "decode\n",
        c.name.c_str(), channels, size_mb, ours.wall_s, samples / ours.wall_s, ours.peak_mb,
        ours.wall_s / plain.wall_s);
    std::printf(
        "%-22s %8d %12.1f %10.3f %14.3g %10.1f   ... and watch every channel's health: %.2fx\n",
        c.name.c_str(), channels, size_mb, watched.wall_s, samples / watched.wall_s,
        watched.peak_mb, watched.wall_s / plain.wall_s);
    std::filesystem::remove(path);
    std::filesystem::remove(drillkit::acquisition::SidecarMapPath(path));
  }
  return 0;
}
