// "Did you mean": the nearest names by edit distance, case aside.
#include "core/suggest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace drillkit {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

TEST(NearestNames, NearestFirstWithinAThirdOfTheName) {
  const std::vector<std::string> columns = {"Weight on Bit", "RPM", "ROP", "Torque", "Depth"};
  // The header said "Weight on Bit"; the map asked for it with its unit appended.
  EXPECT_THAT(NearestNames("Weight on bit kkgf", columns), ElementsAre("Weight on Bit"));
  EXPECT_THAT(NearestNames("weight on bit", columns), ElementsAre("Weight on Bit"));
  EXPECT_THAT(NearestNames("RPN", columns), ElementsAre("RPM"));  // ROP is two edits away
  EXPECT_THAT(NearestNames("torque", columns), ElementsAre("Torque"));
  EXPECT_THAT(NearestNames("gamma", columns), IsEmpty());
}

TEST(DidYouMean, ListsTheNearestOrNothing) {
  const std::vector<std::string> commands = {"simulate", "synth", "fit", "filter-info"};
  EXPECT_EQ(DidYouMean("simulat", commands), "; did you mean \"simulate\"?");
  EXPECT_EQ(DidYouMean("fitt", commands), "; did you mean \"fit\"?");
  EXPECT_EQ(DidYouMean("report", commands), "");
}

}  // namespace
}  // namespace drillkit
