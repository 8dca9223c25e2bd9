// agent::PreStartBroadcast: changes at most every N/30 s (1..4 s), unchanged states every 5 s, the
// complete state (what the world's barrier awaits) at once.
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

TEST(PreStartBroadcastTest, TheStateTheWorldAwaitsGoesOutAtOnce) {
  PreStartBroadcast b(120);  // gap 4 s
  EXPECT_TRUE(b.due(PreStartState{101, 100, 110, false}, 10.0));
  EXPECT_FALSE(b.due(PreStartState{101, 110, 115, false}, 11.0));  // within the gap
  EXPECT_TRUE(b.due(PreStartState{101, 119, 121, true}, 11.5));    // complete: at once
  EXPECT_FALSE(b.due(PreStartState{101, 119, 122, true}, 12.0));   // later changes: the gap
  EXPECT_TRUE(b.due(PreStartState{101, 119, 122, true}, 15.5));
}

}  // namespace
}  // namespace flip::agent
