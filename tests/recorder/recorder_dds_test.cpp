// The real flip_recorder process fed over loopback DDS by this test (world and agents as
// participants here): after SIGTERM it exits 0 with a summary.json and CSVs that match what
// was published. The child runs in its own process group and is signalled only by its PID.
#include "flip/scenario/formation.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/transport/participant.hpp"
#include "flip/world/forest.hpp"
#include "flip/world/map_io.hpp"
#include "flip_test/child_process.hpp"
#include "flip_test/test_domain.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <nlohmann/json.hpp>
#include "flip_test/temp_dir.hpp"

#include <chrono>
#include <fstream>
#include <functional>
#include <thread>

namespace flip::recorder {
namespace {

using namespace std::chrono_literals;
constexpr uint32_t kAgents = 4;

bool waitUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

using flip::testing::ChildProcess;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

size_t lineCount(const std::filesystem::path& p) {
  const std::string text = slurp(p);
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

scenario::Scenario testScenario() {
  scenario::Scenario s;
  s.name = "recorder_dds";
  s.agents.count = static_cast<int>(kAgents);
  s.recorder.rate_hz = 10.0;
  return s;
}

std::vector<std::string> recorderArgs(const flip_test::TempDir& run, uint32_t domain) {
  return {FLIP_RECORDER_EXE,
          "--scenario",
          (run.path() / "scenario.yaml").string(),
          "--domain",
          std::to_string(domain),
          "--index",
          std::to_string(kAgents + 1),
          "--run-dir",
          run.path().string()};
}

std::unique_ptr<transport::Participant> participant(uint32_t domain, uint32_t index) {
  transport::ParticipantConfig c;
  c.domain_id = domain;
  c.participant_index = index;
  c.participant_count = protocol::RunLayout{kAgents}.participantCount();
  c.agent_count = kAgents;
  c.name = "flip_recorder_test_" + std::to_string(index);
  auto p = transport::Participant::create(c);
  if (!p) {
    ADD_FAILURE() << p.error().message;
    return nullptr;
  }
  return std::move(p).value();
}

template <typename T>
std::unique_ptr<transport::Writer<T>> writer(transport::Participant& p) {
  auto w = p.createWriter<T>();
  if (!w) {
    ADD_FAILURE() << w.error().message;
    return nullptr;
  }
  return std::move(w).value();
}

// A wall at x in [40, 40.4] (the formation hovers near x = 30).
protocol::ObstacleMap wallMap() {
  world::ObstacleSet set;
  set.boxes.push_back(
      world::Aabb{Eigen::Vector3d(40.0, -5.0, 0.0), Eigen::Vector3d(40.4, 5.0, 4.0)});
  const auto tree = world::rasterize(
      set, 0.1, world::Aabb{Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(50, 10, 5)});
  const std::string bytes = world::serializeOctree(*tree);
  protocol::ObstacleMap map;
  map.resolution = 0.1;
  map.bounds_max = Eigen::Vector3d(50, 10, 5);
  map.source = "generated:test_wall";
  map.octomap_binary.assign(bytes.begin(), bytes.end());
  return map;
}

TEST(RecorderDdsTest, RecordsAFedFlightAndWritesTheSummaryOnSigterm) {
  flip_test::TempDir run("recorder_dds");
  const scenario::Scenario sc = testScenario();
  std::ofstream(run.path() / "scenario.yaml") << scenario::toYaml(sc);
  const uint32_t domain = flip::testing::leaseTestDomain(0);
  ChildProcess child(recorderArgs(run, domain), run.path() / "recorder.log");
  ASSERT_TRUE(child.started());

  auto world = participant(domain, kAgents);
  ASSERT_TRUE(world);
  auto clock = writer<protocol::ClockTick>(*world);
  auto truth = writer<protocol::GroundTruth>(*world);
  auto events = writer<protocol::Event>(*world);
  auto commands = writer<protocol::Command>(*world);
  auto map = writer<protocol::ObstacleMap>(*world);
  std::vector<std::unique_ptr<transport::Participant>> agents;
  std::vector<std::unique_ptr<transport::Writer<protocol::AgentTrajectory>>> trajectories;
  for (uint32_t i = 0; i < kAgents; ++i) {
    agents.push_back(participant(domain, i));
    ASSERT_TRUE(agents.back());
    trajectories.push_back(writer<protocol::AgentTrajectory>(*agents.back()));
  }
  ASSERT_TRUE(clock && truth && events && commands && map);
  const bool matched = waitUntil(
      [&] {
        bool all = clock->matchedReaders() > 0 && truth->matchedReaders() > 0 &&
                   events->matchedReaders() > 0 && commands->matchedReaders() > 0 &&
                   map->matchedReaders() > 0;
        for (const auto& t : trajectories) all = all && t->matchedReaders() > 0;
        return all;
      },
      20s);
  ASSERT_TRUE(matched) << slurp(run.path() / "recorder.log");
  ASSERT_TRUE(map->publish(wallMap()).ok());

  protocol::Command start;
  start.seq = 1;
  start.kind = protocol::CommandKind::kStart;
  ASSERT_TRUE(commands->publish(start).ok());
  const Eigen::Matrix3Xd desired = scenario::desiredFormation(sc.agents.formation, kAgents).value();
  const Eigen::Vector3d goal = sc.agents.goal_center;
  uint32_t seq = 0;
  int plans_published = 0;
  const int ticks = 100;  // 2 sim s at 50 Hz, in real time
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; k <= ticks; ++k) {
    const double t = 0.02 * k;
    protocol::ClockTick tick;
    tick.sim_time = t;
    tick.tick = static_cast<uint64_t>(k);
    tick.step = 0.02;
    tick.running = true;
    ASSERT_TRUE(clock->publish(tick).ok());
    protocol::GroundTruth g;
    g.sim_time = t;
    g.tick = static_cast<uint64_t>(k);
    const Eigen::Vector3d center = goal - Eigen::Vector3d(std::max(0.0, 1.0 - t), 0, 0);
    for (uint32_t i = 0; i < kAgents; ++i) {
      protocol::AgentState a;
      a.id = i;
      a.position = center + desired.col(i);
      a.velocity = Eigen::Vector3d(t < 1.0 ? 1.0 : 0.0, 0, 0);
      g.agents.push_back(a);
    }
    ASSERT_TRUE(truth->publish(g).ok());
    if (k % 25 == 0) {  // every agent replans twice a sim second
      for (uint32_t i = 0; i < kAgents; ++i) {
        protocol::AgentTrajectory tr;
        tr.agent_id = i;
        tr.seq = ++seq;
        tr.stamp = t;
        tr.trajectory = planning::Trajectory(t + 0.1, Eigen::VectorXd::Constant(2, 1.0),
                                             planning::Coefficients::Zero(12, 3));
        tr.planner.plan_time_ms = 7.5;
        tr.planner.neighbours = kAgents - 1;
        ASSERT_TRUE(trajectories[i]->publish(tr).ok());
        ++plans_published;
      }
    }
    if (k == 30) {
      protocol::Event e;
      e.seq = 1;
      e.kind = protocol::EventKind::kCollisionObstacle;
      e.agent_id = 2;
      e.sim_time = e.end_time = t;
      ASSERT_TRUE(events->publish(e).ok());
      e.seq = 2;
      e.end_time = t + 0.2;
      ASSERT_TRUE(events->publish(e).ok());
    }
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(20 * k));
  }
  std::this_thread::sleep_for(500ms);  // let the last samples arrive
  const auto status = child.terminate(10s);
  ASSERT_TRUE(status.has_value()) << "flip_recorder did not stop on SIGTERM";
  EXPECT_TRUE(status->success()) << status->describe() << "\n"
                                 << slurp(run.path() / "recorder.log");

  const nlohmann::json s = nlohmann::json::parse(slurp(run.path() / "summary.json"));
  EXPECT_EQ(s["final"], true);
  EXPECT_EQ(s["agents"], kAgents);
  EXPECT_EQ(s["agents_reached_goal"], kAgents);
  EXPECT_EQ(s["collisions_obstacle"], 1);
  EXPECT_EQ(s["collisions_agent"], 0);
  EXPECT_NEAR(s["e_dist_mean"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(s["e_dist_normal_mean"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(s["e_dist_final"].get<double>(), 0.0, 1e-6);
  EXPECT_GE(s["plans"].get<int>(), kAgents)  // best effort: most, not necessarily all
      << slurp(run.path() / "recorder.log");
  EXPECT_LE(s["plans"].get<int>(), plans_published);
  EXPECT_NEAR(s["t_plan_mean_ms"].get<double>(), 7.5, 1e-9);
  EXPECT_NEAR(s["t_plan_std_ms"].get<double>(), 0.0, 1e-9);
  EXPECT_GE(s["latency_p50_ms"].get<double>(), 0.0);
  EXPECT_EQ(s["messages_dropped"], 0);
  EXPECT_NEAR(s["sim_duration_s"].get<double>(), 2.0, 0.1);
  EXPECT_GT(s["real_time_factor"].get<double>(), 0.3);
  EXPECT_LT(s["real_time_factor"].get<double>(), 3.0);
  // The wall is more than 8 m from every agent (x <= 31): beyond the 2 m clearance cap.
  EXPECT_DOUBLE_EQ(s["min_obstacle_clearance_m"].get<double>(), 2.0);

  const int rows = s["rows"].get<int>();
  EXPECT_GE(rows, 10);
  EXPECT_LE(rows, 21);
  EXPECT_EQ(lineCount(run.path() / "metrics.csv"), 1u + static_cast<size_t>(rows));
  EXPECT_EQ(lineCount(run.path() / "positions.csv"), 1u + static_cast<size_t>(rows) * kAgents);
  EXPECT_GE(lineCount(run.path() / "planning.csv"), 1u + s["plans"].get<size_t>());
  EXPECT_EQ(lineCount(run.path() / "agents.csv"), 1u + kAgents);
  const std::string event_log = slurp(run.path() / "events.jsonl");
  EXPECT_NE(event_log.find("\"kind\":\"collision_obstacle\""), std::string::npos) << event_log;
  EXPECT_NE(event_log.find("\"kind\":\"start\""), std::string::npos) << event_log;
  EXPECT_NE(event_log.find("\"type\":\"map\""), std::string::npos) << event_log;
  EXPECT_TRUE(nlohmann::json::parse(slurp(run.path() / "progress.json"))["started"].get<bool>());
}

TEST(RecorderDdsTest, SigtermBeforeAnyDataStillWritesASummaryAndExitsZero) {
  flip_test::TempDir run("recorder_dds");
  std::ofstream(run.path() / "scenario.yaml") << scenario::toYaml(testScenario());
  ChildProcess child(recorderArgs(run, flip::testing::leaseTestDomain(1)),
                     run.path() / "recorder.log");
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(waitUntil([&] { return std::filesystem::exists(run.path() / "progress.json"); }, 20s))
      << slurp(run.path() / "recorder.log");
  const auto status = child.terminate(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe() << "\n"
                                 << slurp(run.path() / "recorder.log");
  const nlohmann::json s = nlohmann::json::parse(slurp(run.path() / "summary.json"));
  EXPECT_EQ(s["agents"], kAgents);
  EXPECT_EQ(s["rows"], 0);
  EXPECT_TRUE(s["e_dist_mean"].is_null());
  EXPECT_EQ(s["processes_crashed"], 0);
}

TEST(RecorderDdsTest, BadArgumentsExitWithStatusTwo) {
  flip_test::TempDir run("recorder_dds");
  ChildProcess child({FLIP_RECORDER_EXE, "--domain", "x"}, run.path() / "recorder.log");
  ASSERT_TRUE(child.started());
  const auto status = child.waitExit(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->code, 2) << status->describe();
  EXPECT_NE(slurp(run.path() / "recorder.log").find("--domain"), std::string::npos);
}

}  // namespace
}  // namespace flip::recorder
