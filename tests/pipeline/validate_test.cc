// The validate stage: a log replayed through the model it was synthesised from, and a strata
// column naming a rock the model lacks refused before any log is read.
#include "pipeline/validate.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "model/model_file.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using testing::SourcePath;

// The bound of the replay's own test (tests/validation/replay_test.cc): with the generating
// model every channel fits above 80 % over the whole log.
TEST(ValidateLog, TheGeneratingModelFitsItsLog) {
  const model::DrillModel model =
      model::ReadModelFile(SourcePath("samples/models/delta-mine-1990.json"));
  const model::Strata strata =
      model::ReadStrataFile(SourcePath("samples/strata/synthetic-test-bench.json"));
  const validation::Replay r =
      ValidateLog(SourcePath("samples/logs/feed-steps-five-rocks.flac"), "", model, strata);
  for (std::size_t c = 0; c < 4; ++c) EXPECT_GT(r.overall[c].fit_percent, 80.0) << c;
  EXPECT_EQ(r.per_rock.size(), 5u);
}

TEST(RequireStrataRocks, ARockTheModelLacksIsNamed) {
  model::DrillModel model = model::ReadModelFile(SourcePath("samples/models/delta-mine-1990.json"));
  model.rocks.erase("sandy_shale");
  const model::Strata strata =
      model::ReadStrataFile(SourcePath("samples/strata/synthetic-test-bench.json"));
  try {
    RequireStrataRocks(model, "m.json", strata, "s.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "s.json: layers: expected rocks the model has; m.json has no sandy_shale");
  }
}

}  // namespace
}  // namespace drillkit::pipeline
