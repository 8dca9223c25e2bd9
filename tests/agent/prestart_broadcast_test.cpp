// agent::PreStartBroadcast: changes at most every N/30 s (1..4 s), unchanged states every 5 s.
#include "flip/agent/prestart_broadcast.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

TEST(PreStartBroadcastTest, TheGapGrowsWithTheSwarmBetweenOneAndFourSeconds) {
  EXPECT_DOUBLE_EQ(PreStartBroadcast(3).minGap(), 1.0);
  EXPECT_DOUBLE_EQ(PreStartBroadcast(60).minGap(), 2.0);
  EXPECT_DOUBLE_EQ(PreStartBroadcast(120).minGap(), 4.0);
  EXPECT_DOUBLE_EQ(PreStartBroadcast(1000).minGap(), 4.0);
}

TEST(PreStartBroadcastTest, AChangeWaitsForTheGapAndAnUnchangedStateForTheRefresh) {
  PreStartBroadcast b(60);  // gap 2 s
  const PreStartState waiting{100, 0, 0};
  const PreStartState ready{101, 59, 61};
  EXPECT_TRUE(b.due(waiting, 10.0));  // the first always goes
  EXPECT_FALSE(b.due(waiting, 11.0));
  EXPECT_FALSE(b.due(ready, 11.9));  // changed, but within the gap
  EXPECT_TRUE(b.due(ready, 12.0));
  EXPECT_FALSE(b.due(ready, 16.9));  // unchanged: only the refresh
  EXPECT_TRUE(b.due(ready, 17.0));
  EXPECT_FALSE(b.due(ready, 18.0));
  EXPECT_TRUE(b.due(PreStartState{101, 59, 62}, 19.0));
}

}  // namespace
}  // namespace flip::agent
