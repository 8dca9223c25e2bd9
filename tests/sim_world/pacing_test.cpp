// Tick pacing without catch-up bursts, the achieved rate, and the log-line budget.
#include "flip/sim_world/pacing.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <random>

namespace flip::sim_world {
namespace {

TEST(PacingTest, OnTimeTicksAreOnePeriodApart) {
  TickPacer pacer(PacerParams{0.02, 0.05});
  double d = pacer.next(100.0);
  EXPECT_DOUBLE_EQ(d, 100.02);
  for (int k = 0; k < 100; ++k) {
    const double next = pacer.next(d + 0.001);  // each tick takes 1 ms
    EXPECT_NEAR(next - d, 0.02, 1e-9);
    d = next;
  }
  EXPECT_EQ(pacer.lateTicks(), 0u);
}

TEST(PacingTest, AStallDoesNotCauseABurstOfCatchUpTicks) {
  std::mt19937_64 rng = flip_test::seededRng(8);
  std::uniform_real_distribution<double> work(0.0, 0.005);
  TickPacer pacer(PacerParams{0.02, 0.05});
  double now = 0.0;
  double deadline = pacer.next(now);
  int immediate_after_stall = 0;
  for (int k = 0; k < 500; ++k) {
    now = std::max(now, deadline) + work(rng);  // sleep until the deadline, then work
    if (k == 200) {
      now += 0.5;  // a 25-period stall
    }
    deadline = pacer.next(now);
    if (k > 200 && k < 230 && deadline <= now) {
      ++immediate_after_stall;
    }
    EXPECT_GE(deadline, now - 0.05 - 1e-12);
  }
  EXPECT_LE(immediate_after_stall, 1);
  EXPECT_EQ(pacer.lateTicks(), 1u);
}

TEST(PacingTest, SmallLagsAreMadeUpAndLargerOnesAreNot) {
  TickPacer pacer(PacerParams{0.01, 0.05});
  double d = pacer.next(0.0);
  const double late = d + 0.04;  // woke 40 ms late: within the lag, the schedule holds
  EXPECT_NEAR(pacer.next(late), d + 0.01, 1e-12);
  EXPECT_EQ(pacer.lateTicks(), 0u);
  d += 0.01;
  const double stalled = d + 0.2;  // 200 ms: restart from now
  EXPECT_DOUBLE_EQ(pacer.next(stalled), stalled);
  EXPECT_EQ(pacer.lateTicks(), 1u);
}

TEST(PacingTest, RestartMakesTheNextTickDueAfterOnePeriod) {
  TickPacer pacer(PacerParams{0.1, 0.05});
  pacer.next(0.0);
  pacer.restart(7.0);
  EXPECT_DOUBLE_EQ(pacer.next(7.0), 7.1);
}

TEST(PacingTest, TheRateMeterReportsSimSecondsPerWallSecond) {
  RateMeter m;
  m.start(10.0, 0.0);
  EXPECT_DOUBLE_EQ(m.window(12.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(m.window(13.0, 3.0), 2.0);
  EXPECT_DOUBLE_EQ(m.overall(13.0, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(m.window(13.0, 3.0), 0.0);
}

TEST(PacingTest, TheLineBudgetAllowsABurstThenTheAverageRate) {
  LineBudget budget(5.0, 3.0);
  int allowed = 0;
  for (int i = 0; i < 10; ++i) {
    allowed += budget.allow(0.0) ? 1 : 0;
  }
  EXPECT_EQ(allowed, 3);
  EXPECT_EQ(budget.suppressed(), 7u);
  allowed = 0;
  for (int i = 1; i <= 100; ++i) {  // 10 s at 10 lines/s
    allowed += budget.allow(0.1 * i) ? 1 : 0;
  }
  EXPECT_NEAR(allowed, 50, 2);
}

}  // namespace
}  // namespace flip::sim_world
