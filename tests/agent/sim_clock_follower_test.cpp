// The agent's sim clock through a world restart: ticks taken, extrapolated at the real-time factor
// while they are missing, never back in time, and never extrapolated in lockstep or before the run.
#include "flip/agent/sim_clock_follower.hpp"

#include <gtest/gtest.h>

namespace {

using flip::agent::SimClockFollower;

TEST(SimClockFollowerTest, TakesTicksAndKeepsTimeItselfWhileTheWorldIsSilent) {
  SimClockFollower clock({/*real_time_factor=*/0.5, /*silence_s=*/0.5});
  clock.onTick(4.0, true, false, 100.0);
  EXPECT_DOUBLE_EQ(clock.now(100.4), 4.0);  // a late tick is not a silence
  EXPECT_FALSE(clock.extrapolating());
  EXPECT_DOUBLE_EQ(clock.now(102.0), 5.0);  // 2 wall s at half real time
  EXPECT_TRUE(clock.extrapolating());
  EXPECT_DOUBLE_EQ(clock.now(104.0), 6.0);
  EXPECT_EQ(clock.silences(), 1);
  // The restarted world resumes a little behind the agent's estimate: the clock holds.
  clock.onTick(5.9, true, false, 104.1);
  EXPECT_DOUBLE_EQ(clock.now(104.1), 6.0);
  EXPECT_FALSE(clock.extrapolating());
  clock.onTick(6.2, true, false, 104.6);
  EXPECT_DOUBLE_EQ(clock.now(104.6), 6.2);
}

TEST(SimClockFollowerTest, NeverExtrapolatesInLockstepOrBeforeTheClockRuns) {
  SimClockFollower waiting({1.0, 0.5});
  EXPECT_DOUBLE_EQ(waiting.now(50.0), 0.0);  // no tick yet
  waiting.onTick(0.0, false, false, 50.0);
  EXPECT_DOUBLE_EQ(waiting.now(60.0), 0.0);  // the world has not started the clock
  SimClockFollower lockstep({1.0, 0.5});
  lockstep.onTick(3.0, true, true, 10.0);
  EXPECT_DOUBLE_EQ(lockstep.now(20.0), 3.0);  // the world holds everyone at an instant
  EXPECT_EQ(lockstep.silences(), 0);
}

}  // namespace
