// agent::ProgressMonitor: a stall is no progress within the window away from the goal.
#include "flip/agent/progress_monitor.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

TEST(ProgressMonitorTest, SteadyProgressIsNeverAStall) {
  ProgressMonitor m;
  for (double t = 0.0; t < 30.0; t += 0.5) EXPECT_FALSE(m.update(t, 30.0 - t)) << t;
  EXPECT_EQ(m.stalls(), 0u);
}

TEST(ProgressMonitorTest, NoProgressForTheWindowStartsADetourThatEnds) {
  ProgressParams p;  // window 6 s, progress 0.5 m, detour 6 s
  ProgressMonitor m(p);
  EXPECT_FALSE(m.update(0.0, 12.0));
  EXPECT_FALSE(m.update(3.0, 11.8));  // 0.2 m: not progress
  EXPECT_FALSE(m.update(5.9, 11.7));
  EXPECT_TRUE(m.update(6.0, 11.7));  // stalled
  EXPECT_EQ(m.stalls(), 1u);
  EXPECT_TRUE(m.update(11.9, 11.6));
  EXPECT_TRUE(m.update(12.0, 11.6));  // the detour is over and moved nothing: another one
  EXPECT_EQ(m.stalls(), 2u);
  EXPECT_TRUE(m.update(14.0, 11.0));  // progress during a detour does not cut it short
  EXPECT_FALSE(m.update(18.0, 10.4));
  EXPECT_EQ(m.stalls(), 2u);
}

TEST(ProgressMonitorTest, HoldingAtTheGoalIsNotAStall) {
  ProgressMonitor m;
  for (double t = 0.0; t < 30.0; t += 1.0) EXPECT_FALSE(m.update(t, 0.2));
  EXPECT_EQ(m.stalls(), 0u);
}

TEST(ProgressMonitorTest, AGoalChangeRestartsTheWindow) {
  ProgressMonitor m;
  m.update(0.0, 5.0);
  m.update(5.0, 5.0);
  m.reset();
  EXPECT_FALSE(m.update(5.5, 25.0));  // the new goal is farther: that is not a stall
  EXPECT_FALSE(m.update(11.0, 25.0));
  EXPECT_TRUE(m.update(11.5, 25.0));
}

}  // namespace
}  // namespace flip::agent
