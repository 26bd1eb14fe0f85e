#pragma once

#include <vector>

#include "model/strata.h"
#include "sim/protocol.h"

namespace drillkit::bench {

// A protocol of back-to-back feed-step tests lasting `hours`, recorded at 1 kHz: the long
// field log the ingest and filter benchmarks read.
inline sim::Protocol LongProtocol(double hours) {
  sim::Protocol p;
  p.sample_rate_hz = 1000.0;
  p.start_depth_ft = 1.0;
  p.drilling_feed_psi = 800.0;
  p.drilling_rpm = 60.0;
  p.bailing_air_dies_at_s = 0.4 * hours * 3600.0;
  const int tests = static_cast<int>(hours * 3600.0 / 180.0);
  for (int t = 0; t < tests; ++t) {
    sim::ProtocolTest test;
    test.kind = sim::ProtocolTest::Kind::kFeedSteps;
    test.rpm = 50.0 + 10.0 * (t % 4);
    test.steps = {250, 500, 750, 1000, 750, 500};
    p.tests.push_back(test);
  }
  return p;
}

// 1000 ft of shales and sandstone in 25 ft layers, deep enough for any such protocol.
inline model::Strata LongHoleStrata() {
  std::vector<model::Layer> layers;
  const char* rocks[] = {"sandy_shale", "lawson_shale", "anvil_rock_sandstone"};
  for (int i = 0; i < 40; ++i) layers.push_back({25.0 * i, 25.0 * (i + 1), rocks[i % 3]});
  return model::Strata(layers);
}

}  // namespace drillkit::bench
