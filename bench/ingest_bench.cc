// Ingest of a long field recording: read, calibrate and rebuild hole depth with drillkit's
// RecordingReader (and, in a third row, also watch every channel's health), against
// libsndfile decoding the same file alone (the limit). Each measurement runs in its own child
// process so its peak memory is its own. Usage: ingest_bench [hours=2] [workdir=/tmp]
#include <sndfile.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "acquisition/recording.h"
#include "cli/synth_recording.h"
#include "model/model_file.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Measurement {
  double wall_s = 0.0;
  double peak_mb = 0.0;
};

// Runs `work` in a child; the child writes its wall time to a pipe, the parent reads the
// child's peak resident set from wait4.
template <typename F>
Measurement InChild(F&& work) {
  int fds[2];
  if (pipe(fds) != 0) std::abort();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const auto start = Clock::now();
    work();
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    if (write(fds[1], &wall, sizeof wall) != sizeof wall) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  Measurement m;
  if (read(fds[0], &m.wall_s, sizeof m.wall_s) != sizeof m.wall_s) std::abort();
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::abort();
  m.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return m;
}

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

// A protocol of back-to-back feed-step tests lasting `hours`, recorded at 1 kHz.
drillkit::sim::Protocol LongProtocol(double hours) {
  drillkit::sim::Protocol p;
  p.sample_rate_hz = 1000.0;
  p.start_depth_ft = 1.0;
  p.drilling_feed_psi = 800.0;
  p.drilling_rpm = 60.0;
  p.bailing_air_dies_at_s = 0.4 * hours * 3600.0;
  const int tests = static_cast<int>(hours * 3600.0 / 180.0);
  for (int t = 0; t < tests; ++t) {
    drillkit::sim::ProtocolTest test;
    test.kind = drillkit::sim::ProtocolTest::Kind::kFeedSteps;
    test.rpm = 50.0 + 10.0 * (t % 4);
    test.steps = {250, 500, 750, 1000, 750, 500};
    p.tests.push_back(test);
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const double hours = argc > 1 ? std::atof(argv[1]) : 2.0;
  const std::string workdir = argc > 2 ? argv[2] : "/tmp";
  const auto model = drillkit::model::ReadModelFile(std::string(DRILLKIT_SOURCE_DIR) +
                                                    "/samples/models/delta-mine-1990.json");
  std::vector<drillkit::model::Layer> layers;
  const char* rocks[] = {"sandy_shale", "lawson_shale", "anvil_rock_sandstone"};
  for (int i = 0; i < 40; ++i) layers.push_back({25.0 * i, 25.0 * (i + 1), rocks[i % 3]});
  const drillkit::model::Strata strata(layers);
  std::printf("ingest_bench: %.2f h of a 1 kHz field recording (synth), %d hardware threads\n",
              hours, static_cast<int>(std::thread::hardware_concurrency()));
  std::printf("%-22s %8s %12s %10s %14s %10s\n", "recording", "channels", "size (MB)", "wall (s)",
              "samples/s", "peak (MB)");
  struct Case {
    std::string name;
    drillkit::acquisition::FieldLayout layout;
  };
  for (const Case& c : {Case{"ingest.w64", drillkit::acquisition::FieldLayout::kFull},
                        Case{"ingest.flac", drillkit::acquisition::FieldLayout::kField}}) {
    const std::string path = (std::filesystem::path(workdir) / c.name).string();
    drillkit::cli::SynthRecordingOptions options;
    options.layout = c.layout;
    const auto recording =
        drillkit::cli::WriteSyntheticRecording(model, strata, LongProtocol(hours), options, path);
    drillkit::acquisition::WriteChannelMap(drillkit::acquisition::SidecarMapPath(path),
                                           recording.map);
    const double frames = recording.truth.duration_s * 1000.0;
    const int channels = drillkit::acquisition::ChannelCount(c.layout);
    const double samples = frames * channels;
    const double size_mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    const Measurement plain = InChild([&] { PlainDecode(path); });
    const Measurement ours = InChild([&] { DrillkitIngest(path, false); });
    const Measurement watched = InChild([&] { DrillkitIngest(path, true); });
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
