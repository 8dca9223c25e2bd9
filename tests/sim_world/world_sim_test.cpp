// One world tick end to end without DDS: ground truth, flags, collision and fault events, crash,
// lockstep view, finish; and the CPU cost of a 120-agent tick in a forest.
#include "flip/sim_world/world_sim.hpp"

#include "flip/sim_world/world_map.hpp"
#include "flip/world/forest.hpp"
#include "world_test_support.hpp"

#include <gtest/gtest.h>

#include <time.h>
#include "flip_test/seeded_random.hpp"

#include <random>

namespace flip::sim_world {
namespace {

using testing::hover;
using testing::line;
using testing::randomTrajectory;
using testing::sample;
using testing::smallScenario;

WorldSim makeSim(const scenario::Scenario& s,
                 std::shared_ptr<const octomap::OcTree> tree = nullptr) {
  Result<WorldSetup> setup = setupFromScenario(s, std::move(tree));
  EXPECT_TRUE(setup.ok()) << (setup.ok() ? "" : setup.error().message);
  return WorldSim(std::move(*setup));
}

int countEvents(const std::vector<protocol::Event>& events, protocol::EventKind kind) {
  int n = 0;
  for (const protocol::Event& e : events) {
    n += e.kind == kind ? 1 : 0;
  }
  return n;
}

TEST(WorldSimTest, StartsAreTheFormationAroundTheStartCentre) {
  const scenario::Scenario s = smallScenario(8);
  const Result<WorldSetup> setup = setupFromScenario(s, nullptr);
  ASSERT_TRUE(setup.ok());
  ASSERT_EQ(setup->starts.size(), 8u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : setup->starts) {
    mean += p / 8.0;
  }
  EXPECT_TRUE(mean.isApprox(s.agents.start_center, 1e-9));
  EXPECT_TRUE(setup->goals.goalOf(5).isApprox(setup->starts[5] - s.agents.start_center +
                                              s.agents.goal_center));
}

TEST(WorldSimTest, GroundTruthFollowsTheTrajectoriesTickByTick) {
  WorldSim sim = makeSim(smallScenario(2));
  std::mt19937_64 rng = flip_test::seededRng(4);
  const planning::Trajectory a = randomTrajectory(rng, Eigen::Vector3d(0, -5, 2), 0.0, 3);
  const planning::Trajectory b = randomTrajectory(rng, Eigen::Vector3d(0, 5, 2), 0.0, 3);
  EXPECT_EQ(sim.onTrajectory(sample(0, 1, 0.0, a)), TrackUpdate::kAccepted);
  EXPECT_EQ(sim.onTrajectory(sample(1, 1, 0.0, b)), TrackUpdate::kAccepted);
  std::vector<protocol::Event> events;
  sim.idle(events);
  EXPECT_EQ(countEvents(events, protocol::EventKind::kAgentUp), 2);
  sim.start();
  for (int k = 0; k < 100; ++k) {
    const TickOutput& out = sim.tick();
    const double t = k * 0.02;
    EXPECT_NEAR(out.ground_truth.sim_time, t, 1e-12);
    EXPECT_EQ(out.ground_truth.tick, static_cast<uint64_t>(k));
    ASSERT_EQ(out.ground_truth.agents.size(), 2u);
    // The trajectories may end before t = 2 s: past the end the agents hold (predictPosition).
    EXPECT_TRUE(
        out.ground_truth.agents[0].position.isApprox(*planning::predictPosition(a, t), 1e-12));
    EXPECT_TRUE(
        out.ground_truth.agents[1].position.isApprox(*planning::predictPosition(b, t), 1e-12));
    if (t < std::min(a.endTime(), b.endTime())) {
      EXPECT_TRUE(out.ground_truth.agents[1].position.isApprox(b.positionAt(t), 1e-12));
    }
    EXPECT_EQ(out.ground_truth.agents[0].flags, 0);
    EXPECT_EQ(out.finish, FinishReason::kNotYet);
  }
}

TEST(WorldSimTest, TwoAgentsThatMeetGiveCollisionStartAndEndEvents) {
  WorldSim sim = makeSim(smallScenario(2));
  // Agent 0 flies through agent 1's hover point at 1 m/s: the spheres (r = 0.15) overlap while
  // the centres are closer than 0.3 m, from t = 1.71 to t = 2.31 (ticks 1.72 to 2.30).
  sim.onTrajectory(
      sample(0, 1, 0.0, line(Eigen::Vector3d(-2.01, 0, 2), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)));
  sim.onTrajectory(sample(1, 1, 0.0, hover(Eigen::Vector3d(0, 0, 2), 0.0, 9.0)));
  sim.start();
  std::vector<protocol::Event> events;
  std::vector<double> colliding_times;
  for (int k = 0; k < 200; ++k) {
    const TickOutput& out = sim.tick();
    events.insert(events.end(), out.events.begin(), out.events.end());
    if ((out.ground_truth.agents[1].flags & protocol::kAgentColliding) != 0) {
      colliding_times.push_back(out.ground_truth.sim_time);
    }
  }
  ASSERT_EQ(countEvents(events, protocol::EventKind::kCollisionAgent), 2);
  const protocol::Event* start = nullptr;
  const protocol::Event* end = nullptr;
  for (const protocol::Event& e : events) {
    if (e.kind == protocol::EventKind::kCollisionAgent) {
      (e.detail == "start" ? start : end) = &e;
    }
  }
  ASSERT_TRUE(start && end);
  EXPECT_EQ(start->agent_id, 0u);
  EXPECT_EQ(start->other_id, 1u);
  EXPECT_NEAR(start->sim_time, 1.72, 1e-9);
  EXPECT_NEAR(end->sim_time, 1.72, 1e-9);
  EXPECT_NEAR(end->end_time, 2.32, 1e-9);
  EXPECT_NEAR(end->value, 0.29, 1e-9);  // deepest: centres 0.01 m apart at t = 2.00 and 2.02
  ASSERT_FALSE(colliding_times.empty());
  EXPECT_NEAR(colliding_times.front(), 1.72, 1e-9);
  EXPECT_NEAR(colliding_times.back(), 2.30, 1e-9);
  EXPECT_EQ(sim.collisions().counts().agent, 1u);
}

TEST(WorldSimTest, AnAgentInsideAnObstacleGivesAnObstacleCollisionWithItsDepth) {
  world::ObstacleSet set;
  set.boxes.push_back(world::Aabb{Eigen::Vector3d(1.0, -1.0, 0.0), Eigen::Vector3d(2.0, 1.0, 4.0)});
  std::shared_ptr<octomap::OcTree> tree =
      world::rasterize(set, 0.1, world::Aabb{Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 5)});
  ASSERT_TRUE(tree);
  WorldSim sim = makeSim(smallScenario(2), tree);
  sim.onTrajectory(
      sample(0, 1, 0.0, line(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)));
  sim.onTrajectory(sample(1, 1, 0.0, hover(Eigen::Vector3d(0, 3, 2), 0.0, 9.0)));
  sim.start();
  std::vector<protocol::Event> events;
  for (int k = 0; k < 100; ++k) {  // up to t = 1.98: the sphere leaves the box at t = 2.15
    const TickOutput& out = sim.tick();
    events.insert(events.end(), out.events.begin(), out.events.end());
  }
  ASSERT_EQ(countEvents(events, protocol::EventKind::kCollisionObstacle), 1);  // still inside
  EXPECT_EQ(events.back().agent_id, 0u);
  EXPECT_NEAR(events.back().sim_time, 0.86, 0.041);  // the sphere reaches x = 1.0 at t = 0.85
  EXPECT_GE(events.back().value, 0.0);
  sim.finish(events);
  ASSERT_EQ(countEvents(events, protocol::EventKind::kCollisionObstacle), 2);
  EXPECT_NEAR(events.back().end_time, 2.0, 1e-9);
}

TEST(WorldSimTest, ScheduledFaultsAreCommandedFlaggedAndReported) {
  scenario::Scenario s = smallScenario(3);
  scenario::FaultSpec hover_fault;
  hover_fault.agent = 1;
  hover_fault.fault.kind = protocol::FaultKind::kHover;
  hover_fault.at_s = 1.0;
  hover_fault.until_s = 2.0;
  scenario::FaultSpec crash;
  crash.agent = 2;
  crash.fault.kind = protocol::FaultKind::kCrash;
  crash.at_s = 1.5;
  s.faults = {hover_fault, crash};
  WorldSim sim = makeSim(s);
  for (uint32_t id = 0; id < 3; ++id) {
    sim.onTrajectory(sample(
        id, 1, 0.0, line(Eigen::Vector3d(0, 3.0 * id, 2), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)));
  }
  sim.start();
  std::vector<protocol::Event> events;
  std::vector<protocol::Command> commands;
  for (int k = 0; k <= 140; ++k) {  // before t = 3, when the others would count as silent
    const TickOutput& out = sim.tick();
    events.insert(events.end(), out.events.begin(), out.events.end());
    commands.insert(commands.end(), out.commands.begin(), out.commands.end());
    const double t = out.ground_truth.sim_time;
    const bool hovering = t >= 1.0 - 1e-9 && t < 2.0 - 1e-9;
    EXPECT_EQ((out.ground_truth.agents[1].flags & protocol::kAgentAbnormal) != 0, hovering) << t;
    const bool crashed = t >= 1.5 - 1e-9;
    EXPECT_EQ(out.ground_truth.agents[2].flags & protocol::kAgentDown,
              crashed ? protocol::kAgentDown : 0)
        << t;
    if (crashed) {
      EXPECT_NEAR(out.ground_truth.agents[2].position.x(), 1.5, 1e-9);
    }
    if (k == 140) {
      EXPECT_TRUE(sim.gateAgents()[0].awaited);
      EXPECT_FALSE(sim.gateAgents()[2].awaited);
    }
  }
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_EQ(commands[0].kind, protocol::CommandKind::kFault);
  EXPECT_EQ(commands[0].target, 1u);
  EXPECT_NEAR(commands[0].fault.duration_s, 1.0, 1e-12);
  EXPECT_EQ(commands[1].fault.kind, protocol::FaultKind::kCrash);
  EXPECT_EQ(countEvents(events, protocol::EventKind::kFaultStart), 2);
  EXPECT_EQ(countEvents(events, protocol::EventKind::kFaultEnd), 1);
  EXPECT_EQ(countEvents(events, protocol::EventKind::kAgentDown), 1);
  EXPECT_EQ(sim.onTrajectory(sample(2, 2, 3.0, hover(Eigen::Vector3d::Zero(), 3.0, 1.0))),
            TrackUpdate::kIgnoredCrashed);
}

TEST(WorldSimTest, KilledAndLateAgentsAreAbnormalWhileAbsentAndTheRunWaitsForTheirReturn) {
  scenario::Scenario s = smallScenario(3);
  s.process_faults = {
      {1, scenario::ProcessFaultKind::kKill, 1.0, std::optional<double>(2.0)},
      {2, scenario::ProcessFaultKind::kLateJoin, 1.5, std::nullopt},
  };
  WorldSim sim = makeSim(s);
  EXPECT_TRUE(sim.schedulePending());
  for (uint32_t id = 0; id < 2; ++id) {
    sim.onTrajectory(sample(id, 1, 0.0, hover(Eigen::Vector3d(0, 3.0 * id, 2), 0.0, 9.0)), 5);
  }
  sim.start();
  std::vector<protocol::Event> events;
  for (int k = 0; k <= 150; ++k) {
    const TickOutput& out = sim.tick();
    events.insert(events.end(), out.events.begin(), out.events.end());
    const double t = out.ground_truth.sim_time;
    if (k == 60) {  // t = 1.2: agent 1 killed, agent 2 not up yet
      EXPECT_NE(out.ground_truth.agents[1].flags & protocol::kAgentAbnormal, 0) << t;
      EXPECT_NE(out.ground_truth.agents[1].flags & protocol::kAgentDown, 0) << t;
      EXPECT_NE(out.ground_truth.agents[2].flags & protocol::kAgentAbnormal, 0) << t;
      EXPECT_EQ(out.ground_truth.agents[0].flags, 0) << t;
      EXPECT_TRUE(sim.schedulePending());
    }
    if (k == 80) {  // t = 1.6: the late joiner's first trajectory
      sim.onTrajectory(sample(2, 1, t, hover(Eigen::Vector3d(0, 6, 2), t, 9.0)), 6);
    }
    if (k == 110) {  // t = 2.2: agent 1's new process
      sim.onTrajectory(sample(1, 1, t, hover(Eigen::Vector3d(0, 3, 2), t, 9.0)), 7);
    }
    if (k == 150) {
      for (const protocol::AgentState& a : out.ground_truth.agents) {
        EXPECT_EQ(a.flags & (protocol::kAgentAbnormal | protocol::kAgentDown), 0) << a.id;
      }
      EXPECT_FALSE(sim.schedulePending());
    }
  }
  // Down: the late joiner at the first tick, then the kill; up: 0 and 1 at first, then the late
  // joiner and the restart.
  EXPECT_EQ(countEvents(events, protocol::EventKind::kAgentDown), 2);
  EXPECT_EQ(countEvents(events, protocol::EventKind::kAgentUp), 4);
}

TEST(WorldSimTest, AResumedWorldTakesUpTheBodiesContactsScheduleAndKillsOfTheFirst) {
  scenario::Scenario s = smallScenario(3);
  scenario::FaultSpec hover_fault;
  hover_fault.agent = 2;
  hover_fault.fault.kind = protocol::FaultKind::kHover;
  hover_fault.at_s = 0.5;
  hover_fault.until_s = 6.0;
  s.faults = {hover_fault};
  scenario::CommandSpec goal;
  goal.at_s = 0.8;
  goal.goal_center = Eigen::Vector3d(5, 5, 2);
  s.commands = {goal};
  s.process_faults = {{1, scenario::ProcessFaultKind::kKill, 1.0, std::nullopt},
                      {0, scenario::ProcessFaultKind::kKill, 0.2, std::optional<double>(0.4)}};
  const auto feed = [](WorldSim& sim) {
    // Agent 0 hovers where agent 2 flies through from t = 1.2 to 1.8: a contact open at t = 1.6.
    sim.onTrajectory(sample(0, 1, 0.0, hover(Eigen::Vector3d(1.5, 0, 2), 0.0, 9.0)), 3);
    sim.onTrajectory(
        sample(1, 1, 0.0, line(Eigen::Vector3d(0, 3, 2), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)), 4);
    sim.onTrajectory(
        sample(2, 1, 0.0, line(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 0), 0.0, 9.0)), 5);
  };
  WorldSim first = makeSim(s);
  feed(first);
  first.start();
  std::vector<protocol::Command> issued;
  for (int k = 0; k <= 80; ++k) {  // to t = 1.6: agent 2 inside agent 0's sphere
    if (k == 25) {  // agent 0's new process (source 13), after its kill from 0.2 to 0.4 s
      first.onTrajectory(sample(0, 1, 0.5, hover(Eigen::Vector3d(1.5, 0, 2), 0.5, 9.0)), 13);
    }
    const TickOutput& out = first.tick();
    issued.insert(issued.end(), out.commands.begin(), out.commands.end());
  }
  ASSERT_EQ(first.collisions().counts().agent, 1u);
  ASSERT_EQ(issued.size(), 2u);  // the hover fault, the goal change
  const WorldSnapshot snap = first.snapshot();
  EXPECT_EQ(snap.tick, 80u);

  WorldSim second = makeSim(s);  // no trajectory: agent 1 is dead and nobody sent one yet
  std::vector<protocol::Command> reissued;
  second.resume(snap, 84, reissued);  // the swarm flew on meanwhile
  // Agents 0 (killed and restarted before) and 2 publish, agent 1 is dead: once heard since the
  // checkpoint, they are no longer stale.
  EXPECT_EQ(second.staleTracks(1.6), (std::vector<uint32_t>{0, 2}));
  second.onTrajectory(sample(0, 2, 1.66, hover(Eigen::Vector3d(1.5, 0, 2), 1.66, 9.0)), 13);
  EXPECT_EQ(second.staleTracks(1.6), (std::vector<uint32_t>{2}));
  second.onTrajectory(
      sample(2, 2, 1.66, line(Eigen::Vector3d(1.66, 0, 2), Eigen::Vector3d(1, 0, 0), 1.66, 9.0)),
      5);
  EXPECT_TRUE(second.staleTracks(1.6).empty());
  second.skipTo(85);  // the time spent hearing them
  ASSERT_EQ(reissued.size(), issued.size());
  for (size_t i = 0; i < issued.size(); ++i) {
    EXPECT_EQ(reissued[i].kind, issued[i].kind) << i;
    EXPECT_EQ(reissued[i].sim_time, issued[i].sim_time) << i;
  }
  EXPECT_TRUE(second.goals().center.isApprox(Eigen::Vector3d(5, 5, 2)));
  const TickOutput& out = second.tick();
  EXPECT_NEAR(out.ground_truth.sim_time, 1.7, 1e-12);
  EXPECT_TRUE(out.commands.empty()) << "issued by the first world";
  // The killed agent's body flies its last trajectory on; the others theirs.
  EXPECT_TRUE(out.ground_truth.agents[1].position.isApprox(Eigen::Vector3d(1.7, 3, 2), 1e-9));
  EXPECT_TRUE(out.ground_truth.agents[2].position.isApprox(Eigen::Vector3d(1.7, 0, 2), 1e-9));
  EXPECT_NE(out.ground_truth.agents[1].flags & protocol::kAgentDown, 0);
  EXPECT_NE(out.ground_truth.agents[2].flags & protocol::kAgentAbnormal, 0);  // still hovering
  EXPECT_EQ(out.ground_truth.agents[0].flags & protocol::kAgentDown, 0) << "not overdue";
  // The contact goes on: not a second start.
  EXPECT_EQ(countEvents(out.events, protocol::EventKind::kCollisionAgent), 0);
  EXPECT_EQ(second.collisions().counts().agent, 1u);
  EXPECT_EQ(countEvents(out.events, protocol::EventKind::kAgentDown), 0);
  std::vector<protocol::Event> events;
  for (int k = 0; k < 10; ++k) {
    const TickOutput& o = second.tick();
    events.insert(events.end(), o.events.begin(), o.events.end());
  }
  ASSERT_EQ(countEvents(events, protocol::EventKind::kCollisionAgent), 1);  // its end
  EXPECT_NEAR(events.front().sim_time, 1.22, 1e-9);  // the start the first world saw
  EXPECT_NEAR(events.front().end_time, 1.80, 1e-9);  // centres 2 r apart: no longer touching
}

TEST(WorldSimTest, TheRunEndsAtItsDurationOrWhenTheGoalsAreHeld) {
  scenario::Scenario s = smallScenario(2);
  s.duration_s = 1.0;
  WorldSim sim = makeSim(s);
  sim.start();
  int ticks = 0;
  while (sim.tick().finish == FinishReason::kNotYet) {
    ++ticks;
    ASSERT_LT(ticks, 100);
  }
  EXPECT_EQ(ticks, 50);
  s.duration_s = 30.0;
  WorldSim early = makeSim(s);
  for (uint32_t id = 0; id < 2; ++id) {
    early.onTrajectory(sample(id, 1, 0.0, hover(early.goals().goalOf(id), 0.0, 10.0)));
  }
  early.start();
  FinishReason reason = FinishReason::kNotYet;
  ticks = 0;
  while ((reason = early.tick().finish) == FinishReason::kNotYet) {
    ++ticks;
    ASSERT_LT(ticks, 1000);
  }
  EXPECT_EQ(reason, FinishReason::kGoalsReached);
  EXPECT_EQ(ticks, 100);
}

double threadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The benchmark the brief asks for: 120 agents with random 4-piece trajectories through a
// 40 x 20 x 5 m floor-to-ceiling forest, 50 Hz. Prints the mean and worst thread CPU per tick.
TEST(WorldSimTest, ATickOf120AgentsInAForestCostsAFractionOfItsPeriod) {
  scenario::Scenario s = smallScenario(120);
  s.agents.start_center = Eigen::Vector3d(-15, 0, 2.5);
  s.agents.goal_center = Eigen::Vector3d(15, 0, 2.5);
  s.duration_s = 1000.0;
  s.world.map.kind = scenario::MapKind::kForest;
  scenario::ForestSpec& f = s.world.map.forest;
  f.region_min = Eigen::Vector3d(-20, -10, 0);
  f.region_max = Eigen::Vector3d(20, 10, 5);
  f.obstacle_count = 96;
  f.radius_min_m = 0.15;
  f.radius_max_m = 0.35;
  f.height_min_m = f.height_max_m = 5.0;
  f.ring_count = 20;
  const Result<WorldMap> map = buildWorldMap(s);
  ASSERT_TRUE(map.ok()) << map.error().message;
  WorldSim sim = makeSim(s, map->tree);
  std::mt19937_64 rng = flip_test::seededRng(120);
  std::uniform_real_distribution<double> x(-18, 18), y(-9, 9), z(1, 4);
  for (uint32_t id = 0; id < 120; ++id) {
    sim.onTrajectory(
        sample(id, 1, 0.0, randomTrajectory(rng, Eigen::Vector3d(x(rng), y(rng), z(rng)), 0.0, 4)));
  }
  sim.start();
  const int ticks = 250;
  double total = 0.0, worst = 0.0;
  uint64_t contacts = 0;
  for (int k = 0; k < ticks; ++k) {
    if (k % 50 == 49) {  // everyone replans once a second
      for (uint32_t id = 0; id < 120; ++id) {
        const Eigen::Vector3d p = sim.tracks().track(id).current.positionAt(sim.now());
        sim.onTrajectory(
            sample(id, 2 + k, sim.now(), randomTrajectory(rng, p, sim.now() + 0.1, 4)));
      }
    }
    const double t0 = threadSeconds();
    const TickOutput& out = sim.tick();
    const double dt = threadSeconds() - t0;
    total += dt;
    worst = std::max(worst, dt);
    contacts += out.events.size();
  }
  const double mean_ms = 1e3 * total / ticks;
  std::printf(
      "[ bench    ] 120 agents, %d ticks: mean %.3f ms, max %.3f ms thread CPU per tick "
      "(%.1f %% of one core at 50 Hz); %llu collision contacts started, %llu events\n",
      ticks, mean_ms, 1e3 * worst, mean_ms / 20.0 * 100.0,
      static_cast<unsigned long long>(sim.collisions().counts().obstacle) +
          static_cast<unsigned long long>(sim.collisions().counts().agent),
      static_cast<unsigned long long>(contacts));
  EXPECT_GT(sim.collisions().counts().obstacle, 0u);  // the forest is in the way: checks ran
  EXPECT_LT(mean_ms, 2.0);  // 10 % of a 20 ms period, with margin for a loaded machine
}

}  // namespace
}  // namespace flip::sim_world
