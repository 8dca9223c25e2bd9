// agent::ReplanSchedule: instants k P + phase, skipping missed ones.
#include "flip/agent/replan_schedule.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

TEST(ReplanScheduleTest, TheFirstReplanIsAtOnceThenOnTheGridWithTheAgentsPhase) {
  ReplanSchedule s(0.5, 0.2);
  EXPECT_TRUE(s.due(0.0));
  s.advanceAfter(0.0);
  EXPECT_DOUBLE_EQ(s.next(), 0.2);
  EXPECT_FALSE(s.due(0.19));
  EXPECT_TRUE(s.due(0.2));
  s.advanceAfter(0.2);
  EXPECT_NEAR(s.next(), 0.7, 1e-12);
  EXPECT_TRUE(s.due(0.7 - 1e-10));  // float noise on the clock does not skip a cycle
}

TEST(ReplanScheduleTest, ASlowCycleSkipsTheInstantsItMissed) {
  ReplanSchedule s(0.5, 0.0);
  s.advanceAfter(2.3);  // planned at 2.0, finished after 2.3
  EXPECT_DOUBLE_EQ(s.next(), 2.5);
  s.advanceAfter(3.75);
  EXPECT_DOUBLE_EQ(s.next(), 4.0);
}

TEST(ReplanScheduleTest, AConflictBringsTheNextReplanForwardButNotTooSoonAfterTheLast) {
  ReplanSchedule s(1.0, 0.0);
  s.advanceAfter(2.0);  // next at 3.0
  s.expedite(2.1, 0.25);
  EXPECT_NEAR(s.next(), 2.25, 1e-12);  // not within 0.25 s of the last plan
  s.expedite(2.6, 0.25);
  EXPECT_NEAR(s.next(), 2.25, 1e-12);  // already sooner
  s.advanceAfter(2.25);
  EXPECT_NEAR(s.next(), 3.0, 1e-12);  // the grid resumes
  s.expedite(2.9, 0.25);
  EXPECT_NEAR(s.next(), 2.9, 1e-12);
  s.expedite(2.95, 0.25);
  EXPECT_NEAR(s.next(), 2.9, 1e-12);
}

TEST(ReplanScheduleTest, DelayIsOnePeriodOffTheGrid) {
  ReplanSchedule s(0.5, 0.1);
  s.delay(3.33);
  EXPECT_DOUBLE_EQ(s.next(), 3.83);
}

}  // namespace
}  // namespace flip::agent
