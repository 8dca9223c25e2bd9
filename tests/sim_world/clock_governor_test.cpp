// sim_world::ClockGovernor: the clock slows while the plans take longer than their lead in sim
// time (two windows in a row), in proportion, and comes back up by a quarter per window once they
// take under half of it.
#include "flip/sim_world/clock_governor.hpp"

#include <gtest/gtest.h>

namespace flip::sim_world {
namespace {

ClockGovernorParams params() {
  return {.asked_rate = 0.5, .lead_s = 0.1, .window_s = 2.0, .min_rate_fraction = 0.05};
}

TEST(ClockGovernorTest, KeepsTheAskedRateWhilePlansFitTheirLead) {
  ClockGovernor g(params());
  EXPECT_FALSE(g.update(0.0));                  // opens the first window
  for (int i = 0; i < 50; ++i) g.onPlan(0.15);  // 0.075 s of sim time at 0.5
  EXPECT_FALSE(g.update(1.0));                  // the window is not over
  EXPECT_FALSE(g.update(2.0));
  EXPECT_DOUBLE_EQ(g.rate(), 0.5);
  EXPECT_EQ(g.slowdowns(), 0u);
}

TEST(ClockGovernorTest, SlowsInProportionAfterTwoLateWindowsAndComesBack) {
  ClockGovernor g(params());
  g.update(0.0);
  // 240 agents at 0.5 on two cores: 1.5 s a plan, 0.75 s of sim time against 0.1 s.
  for (int i = 0; i < 100; ++i) g.onPlan(1.5);
  g.onPlan(0.0);                // a hover or a stop says nothing of the planner
  EXPECT_FALSE(g.update(2.0));  // one late window is a burst
  for (int i = 0; i < 100; ++i) g.onPlan(1.5);
  EXPECT_TRUE(g.update(4.0));
  EXPECT_DOUBLE_EQ(g.rate(), 0.35);             // 0.8 x 0.1 / 0.75 is below 0.7: 30 % slower
  for (int i = 0; i < 100; ++i) g.onPlan(0.3);  // 0.105 s at 0.35: still late
  EXPECT_TRUE(g.update(6.0));
  EXPECT_NEAR(g.rate(), 0.35 * 0.8 * 0.1 / 0.105, 1e-12);  // 0.267: in proportion
  EXPECT_EQ(g.slowdowns(), 2u);
  // Between half the lead and the lead: the rate holds.
  for (int i = 0; i < 100; ++i) g.onPlan(0.3);  // 0.08 s at 0.267
  EXPECT_FALSE(g.update(8.0));
  // Plans well within: up by a quarter per window, never above the asked rate.
  for (int w = 0; w < 10; ++w) {
    g.onPlan(0.05);
    g.update(10.0 + 2.0 * w);
  }
  EXPECT_DOUBLE_EQ(g.rate(), 0.5);
  // A window without plans changes nothing.
  EXPECT_FALSE(g.update(100.0));
}

TEST(ClockGovernorTest, NeverGoesBelowItsFloor) {
  ClockGovernor g(params());
  g.update(0.0);
  for (int w = 1; w <= 20; ++w) {
    g.onPlan(100.0);
    g.update(2.0 * w);
  }
  EXPECT_DOUBLE_EQ(g.rate(), 0.5 * 0.05);
}

}  // namespace
}  // namespace flip::sim_world
