// The real flip_world process over loopback DDS, with its two agents and the recorder played by
// this test through the transport: map, ready.json, clock, ground truth, a scripted collision, a
// fault command at its time, the stop, exit 0; and a clean exit on SIGTERM during discovery.
#include "flip/protocol/agent_status.hpp"
#include "flip/scenario/formation.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/sim_world/schedule.hpp"
#include "flip/transport/participant.hpp"
#include "flip/world/map_io.hpp"
#include "flip_test/child_process.hpp"
#include "flip_test/test_domain.hpp"
#include "world_test_support.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>
#include "flip_test/temp_dir.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace flip::sim_world {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::hover;
using testing::line;

using flip::testing::ChildProcess;

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::unique_ptr<transport::Participant> participant(uint32_t domain, uint32_t index) {
  transport::ParticipantConfig c;
  c.domain_id = domain;
  c.participant_index = index;
  c.participant_count = protocol::RunLayout{2}.participantCount();
  c.agent_count = 2;
  c.name = "world_test_" + std::to_string(index);
  Result<std::unique_ptr<transport::Participant>> p = transport::Participant::create(c);
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
  return p.ok() ? std::move(p).value() : nullptr;
}

template <typename T>
std::unique_ptr<T> must(Result<std::unique_ptr<T>> r) {
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : nullptr;
}

struct RunDir {
  flip_test::TempDir temp{"world_dds"};
  fs::path dir = temp.path();
  fs::path scenario = dir / "scenario.yaml";
  explicit RunDir(const scenario::Scenario& s) { std::ofstream(scenario) << scenario::toYaml(s); }
};

scenario::Scenario flightScenario() {
  scenario::Scenario s = testing::smallScenario(2);
  s.name = "flight";
  s.duration_s = 4.0;
  s.world.clock.real_time_factor = 2.0;
  s.world.clock.tick_hz = 50.0;
  s.world.map.kind = scenario::MapKind::kForest;
  s.world.map.forest.region_min = Eigen::Vector3d(4.0, -4.0, 0.0);
  s.world.map.forest.region_max = Eigen::Vector3d(8.0, 4.0, 4.0);
  s.world.map.forest.obstacle_count = 4;
  s.world.map.forest.height_min_m = 4.0;
  s.world.map.forest.height_max_m = 4.0;
  scenario::FaultSpec fault;
  fault.agent = 1;
  fault.fault.kind = protocol::FaultKind::kHover;
  fault.at_s = 1.5;
  fault.until_s = 2.5;
  s.faults = {fault};
  return s;
}

TEST(WorldProcessDdsTest, FliesATwoAgentRunFromDiscoveryToTheStop) {
  const scenario::Scenario s = flightScenario();
  RunDir run(s);
  const Result<scenario::Scenario> loaded = scenario::loadScenario(run.scenario);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const uint32_t domain = flip::testing::leaseTestDomain(0);
  const protocol::RunLayout layout{2};
  auto agent0 = participant(domain, 0);
  auto agent1 = participant(domain, 1);
  auto recorder = participant(domain, layout.recorderIndex());
  ASSERT_TRUE(agent0 && agent1 && recorder);
  auto traj0 = must(agent0->createWriter<protocol::AgentTrajectory>());
  auto traj1 = must(agent1->createWriter<protocol::AgentTrajectory>());
  auto clock = must(agent0->createReader<protocol::ClockTick>());
  auto truth = must(recorder->createReader<protocol::GroundTruth>());
  auto map = must(recorder->createReader<protocol::ObstacleMap>());
  auto events = must(recorder->createReader<protocol::Event>());
  auto commands = must(recorder->createReader<protocol::Command>());
  ASSERT_TRUE(traj0 && traj1 && clock && truth && map && events && commands);

  const Eigen::Matrix3Xd formation = *scenario::desiredFormation(s.agents.formation, 2);
  const Eigen::Vector3d start0 = s.agents.start_center + formation.col(0);
  const Eigen::Vector3d start1 = s.agents.start_center + formation.col(1);
  // After the start agent 0 flies through agent 1 at 1 m/s: contact while the centres are within
  // 0.3 m, from 1.5 s to 2.1 s of sim time for the 1.8 m spacing.
  const Eigen::Vector3d dir = (start1 - start0).normalized();
  const planning::Trajectory flight0 = line(start0, dir, 0.0, 10.0);
  const planning::Trajectory flight1 = hover(start1, 0.0, 10.0);

  const auto t0 = std::chrono::steady_clock::now();
  ChildProcess world(
      {FLIP_WORLD_EXE, "--scenario", run.scenario.string(), "--domain", std::to_string(domain),
       "--index", std::to_string(layout.worldIndex()), "--run-dir", run.dir.string()},
      run.dir / "world.log");
  std::vector<protocol::ClockTick> ticks;
  std::vector<protocol::GroundTruth> truths;
  std::vector<protocol::ObstacleMap> maps;
  std::vector<protocol::Event> got_events;
  std::vector<protocol::Command> got_commands;
  bool running = false, ready_before_start = false;
  double ready_wall_s = -1.0;
  uint32_t seq = 0;
  size_t checked_truths = 0;
  double max_error = 0.0;
  int compared = 0;
  const auto deadline = t0 + 60s;
  while (world.running() && std::chrono::steady_clock::now() < deadline) {
    const size_t before = ticks.size();
    clock->take(ticks);
    for (size_t i = before; i < ticks.size(); ++i) {
      if (ticks[i].running && !running) {
        running = true;  // ready.json is written before the clock starts
        ready_before_start = fs::exists(run.dir / "ready.json");
      }
    }
    if (ready_wall_s < 0.0 && fs::exists(run.dir / "ready.json")) {
      ready_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const uint8_t status = running ? 0 : protocol::toCode(protocol::AgentStatus::kReady);
    ++seq;
    EXPECT_TRUE(traj0
                    ->publish(testing::sample(
                        0, seq, 0.0, running ? flight0 : hover(start0, 0.0, 10.0), status, 1))
                    .ok());
    EXPECT_TRUE(traj1
                    ->publish(testing::sample(
                        1, seq, 0.0, running ? flight1 : hover(start1, 0.0, 10.0), status, 1))
                    .ok());
    truth->take(truths);
    map->take(maps);
    events->take(got_events);
    commands->take(got_commands);
    for (; checked_truths < truths.size(); ++checked_truths) {
      const protocol::GroundTruth& g = truths[checked_truths];
      // Once the flight trajectories have certainly arrived (0.5 s), truth is their sampling.
      if (g.sim_time > 0.5 && g.agents.size() == 2) {
        max_error =
            std::max(max_error, (g.agents[0].position - flight0.positionAt(g.sim_time)).norm());
        max_error = std::max(max_error, (g.agents[1].position - start1).norm());
        ++compared;
      }
    }
    std::this_thread::sleep_for(20ms);
  }
  const auto exit_status = world.waitExit(5s);
  const std::string log = readFile(run.dir / "world.log");
  ASSERT_TRUE(exit_status.has_value()) << "flip_world did not exit\n" << log;
  EXPECT_TRUE(exit_status->success()) << exit_status->describe() << "\n" << log;
  truth->take(truths);
  events->take(got_events);
  commands->take(got_commands);
  clock->take(ticks);

  // The map, and ready.json before the clock ran.
  ASSERT_FALSE(maps.empty()) << log;
  EXPECT_EQ(maps[0].source, "generated:forest");
  const auto tree = world::deserializeOctree(
      std::string_view(reinterpret_cast<const char*>(maps[0].octomap_binary.data()),
                       maps[0].octomap_binary.size()),
      "map");
  ASSERT_TRUE(tree.ok());
  EXPECT_GT((*tree)->getNumLeafNodes(), 0u);
  EXPECT_GT(ready_wall_s, 0.0) << log;
  EXPECT_TRUE(ready_before_start);
  EXPECT_NE(readFile(run.dir / "ready.json").find("\"agents_matched\": 2"), std::string::npos);

  // The clock ran to the duration, then stopped (best effort, depth 1: some ticks are missed).
  ASSERT_FALSE(ticks.empty());
  double last_time = 0.0;
  for (size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_NEAR(ticks[i].step, 0.02, 1e-12);
    EXPECT_GE(ticks[i].sim_time, last_time);
    last_time = ticks[i].sim_time;
    if (i > 0) {
      EXPECT_GT(ticks[i].tick, ticks[i - 1].tick);
    }
  }
  EXPECT_NEAR(last_time, 4.0, 1e-9);
  EXPECT_FALSE(ticks.back().running);
  ASSERT_FALSE(truths.empty());
  EXPECT_NEAR(truths.back().sim_time, 4.0, 1e-9);
  EXPECT_EQ(truths.back().tick, 200u);

  // Ground truth followed the test's trajectories exactly (perfect tracking).
  EXPECT_GT(compared, 20);
  EXPECT_LT(max_error, 1e-9);

  // The scripted collision: a start and an end event between agents 0 and 1.
  int collision_starts = 0, collision_ends = 0, fault_starts = 0;
  for (const protocol::Event& e : got_events) {
    if (e.kind == protocol::EventKind::kCollisionAgent) {
      EXPECT_EQ(e.agent_id, 0u);
      EXPECT_EQ(e.other_id, 1u);
      EXPECT_NEAR(e.sim_time, 1.52, 0.021);
      if (e.end_time > e.sim_time) {
        ++collision_ends;
        EXPECT_NEAR(e.end_time, 2.1, 0.021);
      } else {
        ++collision_starts;
      }
    }
    if (e.kind == protocol::EventKind::kFaultStart) {
      ++fault_starts;
      EXPECT_EQ(e.agent_id, 1u);
      EXPECT_NEAR(e.sim_time, 1.5, 1e-9);
    }
  }
  EXPECT_EQ(collision_starts, 1) << log;
  EXPECT_EQ(collision_ends, 1) << log;
  EXPECT_EQ(fault_starts, 1);

  // Commands: start, the fault at 1.5 s to agent 1, the stop.
  ASSERT_GE(got_commands.size(), 3u) << log;
  EXPECT_EQ(got_commands.front().kind, protocol::CommandKind::kStart);
  bool fault = false;
  for (const protocol::Command& c : got_commands) {
    if (c.kind == protocol::CommandKind::kFault) {
      fault = true;
      EXPECT_EQ(c.target, 1u);
      EXPECT_EQ(c.fault.kind, protocol::FaultKind::kHover);
      EXPECT_NEAR(c.sim_time, 1.5, 1e-9);
      EXPECT_NEAR(c.fault.duration_s, 1.0, 1e-9);
    }
  }
  EXPECT_TRUE(fault);
  EXPECT_EQ(got_commands.back().kind, protocol::CommandKind::kStop);
  EXPECT_NE(log.find("flight over (duration)"), std::string::npos) << log;
}

// Lockstep: the agents hold back their replan for t = 2 s by 0.4 wall s; no tick after 2 s may
// arrive before they publish it, and the clock must go on once they have.
TEST(WorldProcessDdsTest, LockstepHoldsTheClockUntilEveryAgentHasReplanned) {
  scenario::Scenario s = testing::smallScenario(2);
  s.name = "lockstep";
  s.duration_s = 3.0;
  s.world.clock.lockstep = true;
  s.world.clock.real_time_factor = 2.0;
  RunDir run(s);
  const uint32_t domain = flip::testing::leaseTestDomain(2);
  const protocol::RunLayout layout{2};
  auto agent0 = participant(domain, 0);
  auto agent1 = participant(domain, 1);
  auto recorder = participant(domain, layout.recorderIndex());
  ASSERT_TRUE(agent0 && agent1 && recorder);
  auto traj0 = must(agent0->createWriter<protocol::AgentTrajectory>());
  auto traj1 = must(agent1->createWriter<protocol::AgentTrajectory>());
  auto clock = must(agent0->createReader<protocol::ClockTick>());
  auto truth = must(recorder->createReader<protocol::GroundTruth>());
  ASSERT_TRUE(traj0 && traj1 && clock && truth);
  const Eigen::Matrix3Xd formation = *scenario::desiredFormation(s.agents.formation, 2);
  ChildProcess world({FLIP_WORLD_EXE, "--scenario", run.scenario.string(), "--domain",
                      std::to_string(domain), "--index", "2", "--run-dir", run.dir.string()},
                     run.dir / "world.log");
  using Clock = std::chrono::steady_clock;
  std::vector<protocol::ClockTick> ticks;
  bool running = false;
  double now = 0.0;
  uint32_t seq = 0;
  std::optional<Clock::time_point> at_two, released, beyond_two;
  bool early_tick = false;
  const auto deadline = Clock::now() + 60s;
  while (world.running() && Clock::now() < deadline) {
    ticks.clear();
    clock->take(ticks);
    for (const protocol::ClockTick& c : ticks) {
      running = running || c.running;
      if (c.running) {
        now = std::max(now, c.sim_time);
      }
      if (c.sim_time > 2.0 + 1e-9 && !beyond_two) {
        beyond_two = Clock::now();
        early_tick = !released.has_value();
      }
    }
    if (now >= 2.0 - 1e-9 && !at_two) {
      at_two = Clock::now();
    }
    double stamp = std::floor(now + 1e-9);
    if (stamp >= 2.0 && !released) {
      if (Clock::now() - *at_two < 400ms) {
        stamp = 1.0;  // still "planning" the t = 2 s replan
      } else {
        released = Clock::now();
      }
    }
    const uint8_t status = running ? 0 : protocol::toCode(protocol::AgentStatus::kReady);
    ++seq;
    for (uint32_t id = 0; id < 2; ++id) {
      auto& w = id == 0 ? traj0 : traj1;
      const Eigen::Vector3d p = s.agents.start_center + formation.col(id);
      EXPECT_TRUE(
          w->publish(testing::sample(id, seq, stamp, hover(p, stamp, 10.0), status, 1)).ok());
    }
    std::this_thread::sleep_for(10ms);
  }
  const auto status = world.waitExit(5s);
  const std::string log = readFile(run.dir / "world.log");
  ASSERT_TRUE(status.has_value()) << log;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << log;
  ASSERT_TRUE(at_two && released && beyond_two) << log;
  EXPECT_FALSE(early_tick) << "the clock passed t = 2 s before the agents replanned\n" << log;
  EXPECT_GE(*beyond_two - *at_two, 400ms);
  EXPECT_NE(log.find("lockstep timeouts 0"), std::string::npos) << log;
}

TEST(WorldProcessDdsTest, SigtermDuringDiscoveryStopsItCleanly) {
  scenario::Scenario s = testing::smallScenario(3);
  s.name = "sigterm";
  RunDir run(s);
  const uint32_t domain = flip::testing::leaseTestDomain(1);
  ChildProcess world({FLIP_WORLD_EXE, "--scenario", run.scenario.string(), "--domain",
                      std::to_string(domain), "--index", "3", "--run-dir", run.dir.string()},
                     run.dir / "world.log");
  // Wait for its first line (the map), so the participant exists when the signal comes.
  ASSERT_TRUE([&] {
    for (int i = 0; i < 500; ++i) {
      if (readFile(run.dir / "world.log").find("map empty") != std::string::npos) {
        return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }()) << readFile(run.dir / "world.log");
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(kill(world.pid(), SIGTERM), 0);
  const auto status = world.waitExit(5s);
  const std::string log = readFile(run.dir / "world.log");
  ASSERT_TRUE(status.has_value()) << log;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << log;
  EXPECT_NE(log.find("stopping"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(run.dir / "ready.json"));
}

TEST(WorldProcessDdsTest, AWrongIndexOrABadScenarioIsRefused) {
  scenario::Scenario s = testing::smallScenario(2);
  s.name = "refused";
  RunDir run(s);
  ChildProcess wrong({FLIP_WORLD_EXE, "--scenario", run.scenario.string(), "--domain", "21",
                      "--index", "1", "--run-dir", run.dir.string()},
                     run.dir / "wrong.log");
  const auto wrong_exit = wrong.waitExit(10s);
  ASSERT_TRUE(wrong_exit);
  EXPECT_EQ(wrong_exit->code, 1) << wrong_exit->describe();
  EXPECT_NE(readFile(run.dir / "wrong.log").find("--index"), std::string::npos);
  std::ofstream(run.dir / "bad.yaml") << "agents: {count: -3}\n";
  ChildProcess bad({FLIP_WORLD_EXE, "--scenario", (run.dir / "bad.yaml").string(), "--domain", "21",
                    "--index", "2", "--run-dir", run.dir.string()},
                   run.dir / "bad.log");
  const auto bad_exit = bad.waitExit(10s);
  ASSERT_TRUE(bad_exit);
  EXPECT_EQ(bad_exit->code, 2) << bad_exit->describe();
  EXPECT_NE(readFile(run.dir / "bad.log").find("agents.count"), std::string::npos);
}

}  // namespace
}  // namespace flip::sim_world
