// The agent's sim clock: samples taken, run on between them by at most one interval, extrapolated
// at the real-time factor while they are missing (a world restart), never back in time, and never
// run on in lockstep or before the run.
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

TEST(SimClockFollowerTest, RunsOnBetweenSamplesAtMostOneIntervalPastTheLast) {
  SimClockFollower clock({.real_time_factor = 0.5, .silence_s = 1.0, .sample_interval_s = 0.1});
  clock.onTick(2.0, true, false, 10.0);
  EXPECT_DOUBLE_EQ(clock.now(10.1), 2.05);  // half real time between samples
  EXPECT_DOUBLE_EQ(clock.now(10.5), 2.1);   // a late sample: held one interval on
  EXPECT_FALSE(clock.extrapolating());
  // The world runs slow: its next sample is behind the agent, which holds, never going back.
  clock.onTick(2.08, true, false, 10.5);
  EXPECT_DOUBLE_EQ(clock.now(10.5), 2.1);
  // Anchored on the world's 2.08, not on the agent's 2.1: the lead stays within one interval.
  EXPECT_DOUBLE_EQ(clock.now(10.9), 2.18);
  clock.onTick(2.1, true, false, 10.9);
  EXPECT_DOUBLE_EQ(clock.now(11.0), 2.18);
  EXPECT_DOUBLE_EQ(clock.now(11.1), 2.2);
  // The world slowed its clock (world.clock.adaptive): run on at its rate.
  clock.onTick(2.2, true, false, 11.2, 0.1);
  EXPECT_DOUBLE_EQ(clock.rate(), 0.1);
  EXPECT_DOUBLE_EQ(clock.now(11.7), 2.25);
  // A stopped clock is not run on.
  clock.onTick(2.3, false, false, 12.0);
  EXPECT_DOUBLE_EQ(clock.now(12.6), 2.3);
}

TEST(SimClockFollowerTest, NeverExtrapolatesInLockstepOrBeforeTheClockRuns) {
  SimClockFollower waiting({1.0, 0.5});
  EXPECT_DOUBLE_EQ(waiting.now(50.0), 0.0);  // no tick yet
  waiting.onTick(0.0, false, false, 50.0);
  EXPECT_DOUBLE_EQ(waiting.now(60.0), 0.0);  // the world has not started the clock
  SimClockFollower lockstep({1.0, 0.5, 0.1});
  lockstep.onTick(3.0, true, true, 10.0);
  EXPECT_DOUBLE_EQ(lockstep.now(10.05), 3.0);  // not run on between samples either
  EXPECT_DOUBLE_EQ(lockstep.now(20.0), 3.0);   // the world holds everyone at an instant
  EXPECT_EQ(lockstep.silences(), 0);
}

}  // namespace
