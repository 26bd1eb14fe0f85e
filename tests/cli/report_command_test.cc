// drillkit report: one self-contained HTML file with every figure, rendered in headless
// Chromium (Debian's, installed by scripts/setup.sh) to check that every plot is there and
// the page renders without errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Five rocks x five figures (R against W and N, R/N, Warren, P_dist), the rotary step (the
// field layout has no feed set-point, so no feed step figure) and the validation overlay.
TEST(Report, EveryFigureRendersInChromium) {
  const testing::TempDir dir;
  const std::string strata = SourcePath("samples/strata/synthetic-test-bench.json");
  const std::string model = SourcePath("samples/models/delta-mine-1990.json");
  const std::string obs = (dir.path() / "obs.csv").string();
  ASSERT_EQ(RunDrillkit({"observe", SourcePath("samples/logs/actuator-steps.flac"),
                         SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                         SourcePath("samples/logs/speed-steps-five-rocks.flac"), "--strata", strata,
                         "-o", obs})
                .exit_code,
            0);
  ASSERT_EQ(RunDrillkit({"validate", "--model", model,
                         SourcePath("samples/logs/feed-steps-five-rocks.flac"), "--strata", strata,
                         "--output-dir", dir.path().string()})
                .exit_code,
            0);
  const std::string html = (dir.path() / "report.html").string();
  const auto run =
      RunDrillkit({"report", "--model", model, "--observations", obs, "--actuator-log",
                   SourcePath("samples/logs/actuator-steps.flac"), "--validation",
                   (dir.path() / "feed-steps-five-rocks.validation.csv").string(), "-o", html});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string page = testing::ReadText(html);
  EXPECT_EQ(Count(page, "<svg"), 27);
  EXPECT_THAT(page, HasSubstr("like table 5.1"));
  EXPECT_THAT(page, HasSubstr("figure 6.2"));
  EXPECT_THAT(page, HasSubstr("Provenance"));
  EXPECT_EQ(Count(page, "http://") + Count(page, "https://"),
            Count(page, "http://www.w3.org/"));  // nothing fetched from the network

  ASSERT_EQ(std::system("command -v chromium >/dev/null"), 0)
      << "chromium is missing: scripts/setup.sh installs Debian's chromium";
  const auto png = dir.path() / "report.png";
  const auto dom = dir.path() / "dom.html";
  const auto log = dir.path() / "chromium.log";
  const std::string flags =
      "chromium --headless --no-sandbox --disable-gpu --window-size=1280,4000 ";
  ASSERT_EQ(std::system((flags + "--screenshot=" + png.string() + " file://" + html + " >" +
                         log.string() + " 2>&1")
                            .c_str()),
            0);
  ASSERT_EQ(std::system(
                (flags + "--dump-dom file://" + html + " >" + dom.string() + " 2>>" + log.string())
                    .c_str()),
            0);
  EXPECT_GT(std::filesystem::file_size(png), 100000u);   // a blank page is a few kB
  EXPECT_EQ(Count(testing::ReadText(dom), "<svg"), 27);  // every plot in the rendered page
  EXPECT_EQ(Count(testing::ReadText(log), "Uncaught"), 0);
}

TEST(Report, BadInputIsOneLineExitTwoAndNothingWritten) {
  const testing::TempDir dir;
  const std::string bad = dir.Write("v.csv", "not,a,validation\n");
  const auto run =
      RunDrillkit({"report", "--model", SourcePath("samples/models/delta-mine-1990.json"),
                   "--validation", bad, "-o", (dir.path() / "r.html").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("v.csv: header: expected a drillkit validate series"));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"v.csv"});
}

}  // namespace
}  // namespace drillkit::cli
