// The lockstep gate: which ticks are replanning instants, holding, releasing, timing out.
#include "flip/sim_world/lockstep.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flip::sim_world {
namespace {

TEST(LockstepTest, TheInstantIsTheFirstTickAtOrAfterEachPeriod) {
  for (const double hz : {50.0, 3.3333333333333335, 7.0, 1.0}) {
    LockstepGate gate(LockstepParams{1.0, 5.0});
    const double step = 1.0 / hz;
    int instants = 0;
    for (int k = 0; k < static_cast<int>(20 * hz); ++k) {
      const double t = k / hz;
      const double instant = gate.instantAt(t, step);
      // Reference: some multiple of P lies in (t - step, t].
      const double m = std::ceil((t - step) / 1.0 + 1e-9);
      const bool expected = m <= t + 1e-9;
      EXPECT_EQ(!std::isnan(instant), expected) << "hz " << hz << " tick " << k;
      if (!std::isnan(instant)) {
        ++instants;
        EXPECT_LE(instant, t + 1e-9);
        EXPECT_GT(instant, t - step);
      }
    }
    EXPECT_EQ(instants, 20) << hz;
  }
}

TEST(LockstepTest, HoldsUntilEveryAwaitedAgentHasReplanned) {
  LockstepGate gate(LockstepParams{1.0, 5.0});
  EXPECT_EQ(gate.poll({}, 0.0), GateState::kOpen);  // not armed
  std::vector<GateAgent> agents{{true, 1.0}, {true, 2.0}, {false, 0.0}};
  gate.arm(3.0, 100.0);
  EXPECT_EQ(gate.poll(agents, 100.1), GateState::kHolding);
  EXPECT_EQ(gate.waitingFor(), 2u);
  agents[0].stamp = 3.0;
  EXPECT_EQ(gate.poll(agents, 100.2), GateState::kHolding);
  EXPECT_EQ(gate.waitingFor(), 1u);
  agents[1].stamp = 3.0 - 1e-9;  // the same instant up to rounding
  EXPECT_EQ(gate.poll(agents, 100.3), GateState::kOpen);
  EXPECT_FALSE(gate.armed());
  EXPECT_EQ(gate.instants(), 1u);
  EXPECT_EQ(gate.timeouts(), 0u);
  EXPECT_NEAR(gate.waitedTotal(), 0.3, 1e-9);
}

TEST(LockstepTest, AHungAgentIsWaitedForAtMostTheWallLimit) {
  LockstepGate gate(LockstepParams{1.0, 5.0});
  const std::vector<GateAgent> agents{{true, 3.0}, {true, 1.0}};
  gate.arm(4.0, 10.0);
  EXPECT_EQ(gate.poll(agents, 14.9), GateState::kHolding);
  EXPECT_EQ(gate.poll(agents, 15.0), GateState::kTimedOut);
  EXPECT_EQ(gate.timeouts(), 1u);
  EXPECT_EQ(gate.poll(agents, 15.1), GateState::kOpen);
}

TEST(LockstepTest, NoAwaitedAgentOpensAtOnce) {
  LockstepGate gate(LockstepParams{1.0, 5.0});
  gate.arm(1.0, 0.0);
  EXPECT_EQ(gate.poll({{false, -1.0}}, 0.0), GateState::kOpen);
}

}  // namespace
}  // namespace flip::sim_world
