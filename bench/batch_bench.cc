// drillkit batch over a synthetic fleet: HOLES holes (a feed test and a speed test each in
// the first rock, 100 Hz, seeds 1..HOLES) run through observe, fit and validate on 1 thread
// and on every core, and on every core into a fleet store (--store); holes per second, the
// scaling and the store's cost. The holes are made first, untimed.
// Usage: batch_bench [holes=100] [workdir=/tmp]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "model/model_file.h"
#include "pipeline/synth_recording.h"

namespace {

drillkit::sim::Protocol HoleProtocol() {
  drillkit::sim::Protocol p;
  p.sample_rate_hz = 100.0;
  p.start_depth_ft = 1.0;
  drillkit::sim::ProtocolTest feed;
  feed.kind = drillkit::sim::ProtocolTest::Kind::kFeedSteps;
  feed.rpm = 60.0;
  feed.steps = {500, 750, 1000, 1250, 1500};
  drillkit::sim::ProtocolTest speed;
  speed.kind = drillkit::sim::ProtocolTest::Kind::kSpeedSteps;
  speed.feed_psi = 1000.0;
  speed.steps = {30, 50, 70, 90};
  p.tests = {feed, speed};
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const int holes = argc > 1 ? std::atoi(argv[1]) : 100;
  const std::filesystem::path work =
      std::filesystem::path(argc > 2 ? argv[2] : "/tmp") / "drillkit-batch-bench";
  std::filesystem::remove_all(work);
  std::filesystem::create_directories(work);
  const std::string source = DRILLKIT_SOURCE_DIR;
  const auto model =
      drillkit::model::ReadModelFile(source + "/samples/models/delta-mine-1990.json");
  const auto strata =
      drillkit::model::ReadStrataFile(source + "/samples/strata/synthetic-test-bench.json");
  std::ofstream manifest(work / "fleet.json");
  manifest << "{\"schema\": \"drillkit.batch/1\", \"output_dir\": \"out\", \"run\": [\"observe\", "
              "\"fit\", \"validate\"], \"model\": \""
           << source << "/samples/models/delta-mine-1990.json\", \"strata\": \"" << source
           << "/samples/strata/synthetic-test-bench.json\", \"holes\": [";
  for (int h = 0; h < holes; ++h) {
    const std::string path = (work / ("hole-" + std::to_string(h) + ".flac")).string();
    drillkit::pipeline::SynthRecordingOptions options;
    options.seed = static_cast<std::uint64_t>(h + 1);
    const auto recording =
        drillkit::pipeline::WriteSyntheticRecording(model, strata, HoleProtocol(), options, path);
    drillkit::acquisition::WriteChannelMap(drillkit::acquisition::SidecarMapPath(path),
                                           recording.map);
    manifest << (h ? ", " : "") << "{\"log\": \"" << path << "\"}";
  }
  manifest << "]}\n";
  manifest.close();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("batch_bench: %d synth holes (observe, fit, validate each), %u hardware threads\n",
              holes, cores);
  // The batch from nothing on `jobs` threads, into a fresh fleet store or none; its wall time.
  const auto run = [&](unsigned jobs, bool store) {
    std::filesystem::remove_all(work / "out");
    std::filesystem::remove(work / "fleet.sqlite");
    const std::string command = std::string(DRILLKIT_BINARY) + " batch " +
                                (work / "fleet.json").string() + " --jobs " + std::to_string(jobs) +
                                (store ? " --store " + (work / "fleet.sqlite").string() : "") +
                                " > /dev/null";
    const auto start = std::chrono::steady_clock::now();
    if (std::system(command.c_str()) != 0) return -1.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const double one = run(1, false);
  const double all = run(cores, false);
  const double stored = run(cores, true);
  if (one < 0.0 || all < 0.0 || stored < 0.0) return 1;
  std::printf("1 thread(s): %.2f s, %.1f holes/s\n", one, holes / one);
  std::printf("%u thread(s): %.2f s, %.1f holes/s, %.2fx one thread\n", cores, all, holes / all,
              one / all);
  // The store's cost: each hole's steps, observations and laws in one transaction.
  std::printf("%u thread(s) into a fleet store: %.2f s, %.1f holes/s, %.2fx without the store\n",
              cores, stored, holes / stored, all / stored);
  std::filesystem::remove_all(work);
  return 0;
}
