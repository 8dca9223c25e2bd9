// Faults and timed commands from a scenario: windows, kFault commands, once-only issuing, goals.
#include "flip/sim_world/schedule.hpp"
#include "flip/scenario/formation.hpp"

#include "flip/planning/formations.hpp"
#include "world_test_support.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <random>

namespace flip::sim_world {
namespace {

using testing::smallScenario;

scenario::Scenario faultyScenario() {
  scenario::Scenario s = smallScenario(6);
  scenario::FaultSpec drift;
  drift.agent = 2;
  drift.fault.kind = protocol::FaultKind::kDrift;
  drift.at_s = 5.0;
  drift.until_s = 8.0;
  drift.fault.drift_velocity_mps = Eigen::Vector3d(0.1, -0.2, 0.3);
  scenario::FaultSpec crash;
  crash.agent = 4;
  crash.fault.kind = protocol::FaultKind::kCrash;
  crash.at_s = 2.0;
  crash.until_s = 3.0;
  scenario::FaultSpec wander;
  wander.agent = 1;
  wander.fault.kind = protocol::FaultKind::kWander;
  wander.at_s = 1.0;
  wander.fault.wander_radius_m = 2.5;
  wander.fault.wander_speed_mps = 0.7;
  s.faults = {drift, crash, wander};
  scenario::CommandSpec both;
  both.at_s = 4.0;
  both.goal_center = Eigen::Vector3d(5.0, 5.0, 3.0);
  scenario::FormationSpec heart;
  heart.shape = scenario::FormationShape::kHeart;
  both.formation = heart;
  scenario::CommandSpec goal;
  goal.at_s = 6.5;
  goal.goal_center = Eigen::Vector3d(-1.0, 0.0, 2.0);
  s.commands = {both, goal};
  return s;
}

TEST(ScheduleTest, FaultsBecomeWindowsWithTheirParameters) {
  const Result<Schedule> s = buildSchedule(faultyScenario());
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->faults.size(), 3u);
  EXPECT_EQ(s->faults[0].agent, 1u);  // sorted by start
  const FaultWindow& wander = s->faults[0];
  EXPECT_EQ(wander.kind(), protocol::FaultKind::kWander);
  EXPECT_DOUBLE_EQ(wander.fault.wander_speed_mps, 0.7);
  EXPECT_DOUBLE_EQ(wander.fault.wander_radius_m, 2.5);
  EXPECT_NE(wander.fault.wander_seed, 0u);
  EXPECT_EQ(wander.end_s, kForever);
  EXPECT_EQ(s->faults[1].kind(), protocol::FaultKind::kCrash);
  EXPECT_EQ(s->faults[1].end_s, kForever);  // a crash is permanent
  EXPECT_EQ(s->faults[1].fault.duration_s, 0.0);
  const FaultWindow& drift = s->faults[2];
  EXPECT_EQ(drift.fault.drift_velocity_mps, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(drift.fault.wander_seed, 0u);
  const protocol::Command c = faultCommand(drift);
  EXPECT_EQ(c.kind, protocol::CommandKind::kFault);
  EXPECT_EQ(c.target, 2u);
  EXPECT_DOUBLE_EQ(c.sim_time, 5.0);
  EXPECT_EQ(c.fault.kind, protocol::FaultKind::kDrift);
  EXPECT_DOUBLE_EQ(c.fault.duration_s, 3.0);
  EXPECT_EQ(faultCommand(wander).fault.duration_s, 0.0);
}

TEST(ScheduleTest, WanderSeedsDifferPerAgentAndFaultAndFollowTheScenarioSeed) {
  scenario::FaultSpec w;
  w.fault.kind = protocol::FaultKind::kWander;
  const uint64_t base = faultWindow(w, 1, 0).fault.wander_seed;
  EXPECT_EQ(faultWindow(w, 1, 0).fault.wander_seed, base);
  EXPECT_NE(faultWindow(w, 2, 0).fault.wander_seed, base);
  EXPECT_NE(faultWindow(w, 1, 1).fault.wander_seed, base);
  w.agent = 3;
  EXPECT_NE(faultWindow(w, 1, 0).fault.wander_seed, base);
}

TEST(ScheduleTest, ACommandWithGoalAndFormationGivesBothInOrder) {
  const scenario::Scenario scenario = faultyScenario();
  const Result<Schedule> s = buildSchedule(scenario);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->commands.size(), 3u);
  EXPECT_EQ(s->commands[0].kind, protocol::CommandKind::kGoalChange);
  EXPECT_EQ(s->commands[1].kind, protocol::CommandKind::kFormationChange);
  EXPECT_EQ(s->commands[2].kind, protocol::CommandKind::kGoalChange);
  EXPECT_EQ(s->commands[0].target, protocol::kNoAgent);
  planning::FormationSpec heart;
  heart.shape = planning::FormationShape::kHeart;
  heart.agents = 6;
  heart.spacing_m = scenario.agents.formation.spacing_m;
  heart.seed = scenario.agents.formation.seed;
  const Result<Eigen::Matrix3Xd> expected = planning::makeFormation(heart);
  ASSERT_TRUE(expected.ok());
  ASSERT_EQ(s->commands[1].formation.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(s->commands[1].formation[i].isApprox(expected->col(i))) << i;
  }
}

TEST(ScheduleTest, AnImpossibleFormationIsAnErrorNamingTheCommand) {
  scenario::Scenario s = faultyScenario();
  s.commands[1].formation = scenario::FormationSpec{};
  s.commands[1].formation->shape = scenario::FormationShape::kRocket;  // needs 120 agents
  const Result<Schedule> r = buildSchedule(s);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("commands[1].formation"), std::string::npos)
      << r.error().message;
}

TEST(ScheduleTest, RunnerIssuesEverythingOnceInTimeOrderWhateverTheTickSize) {
  std::mt19937_64 rng = flip_test::seededRng(3);
  std::uniform_real_distribution<double> step(0.01, 0.7);
  for (int trial = 0; trial < 20; ++trial) {
    ScheduleRunner runner(*buildSchedule(faultyScenario()));
    std::vector<protocol::Command> commands;
    std::vector<FaultTransition> transitions;
    double last_time = -1.0;
    for (double t = 0.0; t < 12.0; t += step(rng)) {
      const size_t before = commands.size();
      runner.advance(t, commands, transitions);
      for (size_t i = before; i < commands.size(); ++i) {
        EXPECT_LE(commands[i].sim_time, t);
        EXPECT_GE(commands[i].sim_time, last_time);
      }
      last_time = t;
    }
    // 3 fault commands and 3 scheduled commands; starts of 3 faults and the end of the drift.
    EXPECT_EQ(commands.size(), 6u);
    ASSERT_EQ(transitions.size(), 4u);
    EXPECT_FALSE(runner.pending());
    int ends = 0;
    for (const FaultTransition& f : transitions) {
      ends += f.start ? 0 : 1;
      if (!f.start) {
        EXPECT_EQ(f.fault.agent, 2u);
      }
    }
    EXPECT_EQ(ends, 1);
  }
}

TEST(ScheduleTest, ActiveFaultAndCrashFollowTheWindows) {
  ScheduleRunner runner(*buildSchedule(faultyScenario()));
  EXPECT_EQ(runner.activeFault(2, 4.99), nullptr);
  ASSERT_NE(runner.activeFault(2, 5.0), nullptr);
  EXPECT_EQ(runner.activeFault(2, 5.0)->kind(), protocol::FaultKind::kDrift);
  EXPECT_EQ(runner.activeFault(2, 8.0), nullptr);
  EXPECT_FALSE(runner.crashed(4, 1.9));
  EXPECT_TRUE(runner.crashed(4, 2.0));
  EXPECT_TRUE(runner.crashed(4, 100.0));
  EXPECT_NE(runner.activeFault(4, 100.0), nullptr);
  EXPECT_TRUE(runner.pending());
}

TEST(ScheduleTest, GoalsFollowGoalAndFormationCommands) {
  const scenario::Scenario scenario = faultyScenario();
  Goals goals;
  goals.center = scenario.agents.goal_center;
  goals.formation = *scenario::desiredFormation(scenario.agents.formation, 6);
  const Eigen::Vector3d before = goals.goalOf(3);
  const Result<Schedule> s = buildSchedule(scenario);
  EXPECT_TRUE(goals.apply(s->commands[0]));
  EXPECT_TRUE(goals.goalOf(3).isApprox(before - scenario.agents.goal_center +
                                       Eigen::Vector3d(5.0, 5.0, 3.0)));
  EXPECT_TRUE(goals.apply(s->commands[1]));
  EXPECT_TRUE(
      goals.goalOf(3).isApprox(Eigen::Vector3d(5.0, 5.0, 3.0) + s->commands[1].formation[3]));
  protocol::Command wrong = s->commands[1];
  wrong.formation.pop_back();
  EXPECT_FALSE(goals.apply(wrong));
  protocol::Command stop;
  stop.kind = protocol::CommandKind::kStop;
  EXPECT_FALSE(goals.apply(stop));
}

}  // namespace
}  // namespace flip::sim_world
