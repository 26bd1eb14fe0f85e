// The report's data: the observations re-fitted with the model's longest insert, the step
// log's actuators, each fitted or with why not.
#include "pipeline/report_data.h"

#include <gtest/gtest.h>

#include <fstream>

#include "model/model_file.h"
#include "pipeline/observe_logs.h"
#include "tests/test_support.h"

namespace drillkit::pipeline {
namespace {

using testing::SourcePath;

TEST(GatherReportData, RefitsTheObservationsAndFitsTheStepLog) {
  const testing::TempDir dir;
  const std::string actuator_log = SourcePath("samples/logs/actuator-steps.flac");
  ObserveRequest request;
  request.logs = {actuator_log, SourcePath("samples/logs/feed-steps-five-rocks.flac")};
  const ObservedLogs observed = ObserveLogs(
      request, model::ReadStrataFile(SourcePath("samples/strata/synthetic-test-bench.json")));
  const std::string table = (dir.path() / "observations.csv").string();
  {
    std::ofstream out(table);
    regression::WriteObservationsCsv(observed.table, out);
  }
  const ReportData data =
      GatherReportData(SourcePath("samples/models/delta-mine-1990.json"), table, actuator_log);
  ASSERT_TRUE(data.table);
  EXPECT_EQ(data.table->rows.size(), observed.table.rows.size());
  // The same fit as the table's own (the CSV keeps 10 digits: the estimates agree to 1e-6).
  const regression::SteadyStateFits direct = regression::FitSteadyState(observed.table);
  ASSERT_EQ(data.fits.rocks.size(), direct.rocks.size());
  for (std::size_t i = 0; i < direct.rocks.size(); ++i) {
    EXPECT_NEAR(data.fits.rocks[i].PowerLaw()->x.value, direct.rocks[i].PowerLaw()->x.value, 1e-6);
  }
  ASSERT_TRUE(data.actuators);
  ASSERT_EQ(data.actuators->actuators.size(), 2u);
  const ReportedActuator& rotary = data.actuators->actuators[0];
  ASSERT_TRUE(rotary.fit);
  EXPECT_NEAR(rotary.fit->Rotary()->wn_rad_per_s.value, 4.7, 0.05 * 4.7);  // eq 6.2's wn
  for (const ReportedActuator& a : data.actuators->actuators) {
    EXPECT_NE(a.fit.has_value(), !a.not_fitted.empty()) << a.name;
  }
  EXPECT_NE(data.actuators->filters.find("50 Hz"), std::string::npos);
}

}  // namespace
}  // namespace drillkit::pipeline
