// Recorder fed synthetic messages (no DDS): rows on the sim clock after the start only, the
// summary's statistics from what was fed, goal changes in agents_reached_goal, files flushed
// within the period, and progress.json / summary.json as whole JSON objects.
#include "flip/recorder/recorder.hpp"

#include "flip/planning/formations.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <unistd.h>
#include <nlohmann/json.hpp>
#include "flip_test/seeded_random.hpp"

#include <cmath>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

namespace flip::recorder {
namespace {

constexpr int kAgents = 8;

std::vector<std::string> lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

Eigen::Matrix3Xd cube() {
  planning::FormationSpec spec;
  spec.agents = kAgents;
  spec.spacing_m = 1.8;
  return planning::makeFormation(spec).value();
}

// The formation centred at `center`, agent `odd` displaced by `offset`.
protocol::GroundTruth formationAt(double t, const Eigen::Vector3d& center, int odd = -1,
                                  const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  const Eigen::Matrix3Xd d = cube();
  protocol::GroundTruth g;
  g.sim_time = t;
  for (int i = 0; i < kAgents; ++i) {
    protocol::AgentState a;
    a.id = static_cast<uint32_t>(i);
    a.position = center + d.col(i) + (i == odd ? offset : Eigen::Vector3d::Zero());
    g.agents.push_back(a);
  }
  return g;
}

protocol::ClockTick tickAt(double t, bool running = true) {
  protocol::ClockTick c;
  c.sim_time = t;
  c.step = 0.02;
  c.running = running;
  return c;
}

struct Fixture {
  flip_test::TempDir dir{"recorder"};
  std::unique_ptr<Recorder> recorder;
  explicit Fixture(double summary_period_s = 0.0) {
    RecorderParams params;
    params.run_dir = dir.path();
    params.rate_hz = 10.0;
    params.summary_period_s = summary_period_s;
    auto r = Recorder::create(params, Eigen::Vector3d(30, 0, 2), cube());
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    recorder = std::move(r).value();
  }
};

TEST(RecorderTest, RecordsRowsAtTheRateOnlyAfterTheStart) {
  Fixture f;
  Recorder& r = *f.recorder;
  for (int k = 0; k < 20; ++k) {  // before the start: the world waits
    r.onClock(tickAt(0.0, false), 0.1 * k);
    r.onGroundTruth(formationAt(0.0, Eigen::Vector3d(0, 0, 2)), 0.1 * k);
  }
  EXPECT_FALSE(r.started());
  protocol::Command start;
  start.kind = protocol::CommandKind::kStart;
  r.onCommand(start, 2.0);
  // 3 sim s at 50 Hz, paced at a real-time factor of 0.5 (2 wall s per sim s).
  for (int k = 1; k <= 150; ++k) {
    const double t = 0.02 * k;
    r.onClock(tickAt(t), 2.0 + 2.0 * t);
    r.onGroundTruth(formationAt(t, Eigen::Vector3d(10.0 * t / 3.0, 0, 2)), 2.0 + 2.0 * t);
  }
  ASSERT_TRUE(r.finish(10.0).ok());
  const auto metrics = lines(f.dir.path() / "metrics.csv");
  ASSERT_FALSE(metrics.empty());
  EXPECT_EQ(metrics[0].substr(0, 19), "sim_time_s,wall_s,s");
  // Rows at 0.1, 0.2, ..., 3.0 (the first tick after the start is 0.02, then every 0.1 s).
  const int rows = static_cast<int>(metrics.size()) - 1;
  EXPECT_GE(rows, 30);
  EXPECT_LE(rows, 31);
  EXPECT_EQ(lines(f.dir.path() / "positions.csv").size(), 1u + static_cast<size_t>(rows) * kAgents);

  const nlohmann::json s = readJson(f.dir.path() / "summary.json");
  EXPECT_EQ(s["final"], true);
  EXPECT_EQ(s["agents"], kAgents);
  EXPECT_EQ(s["rows"], rows);
  EXPECT_NEAR(s["e_dist_mean"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(s["e_dist_final"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(s["sim_duration_s"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(s["real_time_factor"].get<double>(), 0.5, 1e-6);
  EXPECT_NEAR(s["min_agent_distance_m"].get<double>(), planning::minPairwiseDistance(cube()), 1e-9);
  EXPECT_TRUE(s["min_obstacle_clearance_m"].is_null());  // no map
  EXPECT_EQ(s["processes_crashed"], 0);
  for (const char* key :
       {"agents_reached_goal", "collisions_obstacle", "collisions_agent", "e_dist_normal_mean",
        "t_plan_mean_ms", "t_plan_std_ms", "wall_duration_s", "messages_dropped", "laplacian_mean",
        "latency_p50_ms", "latency_p99_ms", "messages_delayed", "plans", "plan_failures",
        "normal_agents"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
}

TEST(RecorderTest, AbnormalAgentRaisesOnlyTheAllAgentError) {
  Fixture f;
  Recorder& r = *f.recorder;
  r.onClock(tickAt(0.02), 0.0);
  for (int k = 1; k <= 50; ++k) {
    protocol::GroundTruth g =
        formationAt(0.02 * k, Eigen::Vector3d(0, 0, 2), 2, Eigen::Vector3d(3, 0, 0));
    g.agents[2].flags = protocol::kAgentAbnormal;
    r.onGroundTruth(g, 0.02 * k);
  }
  ASSERT_TRUE(r.finish(1.0).ok());
  const nlohmann::json s = readJson(f.dir.path() / "summary.json");
  EXPECT_GT(s["e_dist_mean"].get<double>(), 0.1);
  EXPECT_NEAR(s["e_dist_normal_mean"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(s["normal_agents"], kAgents - 1);
}

TEST(RecorderTest, SummarisesPlanningNetworkAndCollisionsFromTheMessages) {
  Fixture f;
  Recorder& r = *f.recorder;
  std::mt19937_64 rng = flip_test::seededRng(41);
  std::uniform_real_distribution<double> ms(5.0, 50.0);
  protocol::AgentTrajectory t;
  t.trajectory = planning::Trajectory(0.0, Eigen::VectorXd::Constant(1, 2.0),
                                      planning::Coefficients::Zero(6, 3));
  protocol::ReceiveInfo info;
  t.planner.status = 101;  // kReady before the start: not a replan
  r.onTrajectory(t, info);
  r.onClock(tickAt(0.02), 0.0);
  std::vector<double> plan_ms;
  uint32_t seq = 1;
  for (int round = 0; round < 5; ++round) {
    r.onClock(tickAt(1.0 + round), 1.0 + round);
    for (uint32_t id = 0; id < kAgents; ++id) {
      t.agent_id = id;
      t.seq = ++seq;
      t.stamp = 1.0 + round - 0.25;  // a quarter sim second old at receipt
      t.planner.status = round == 2 && id == 1 ? 4 : 0;
      t.planner.plan_time_ms = ms(rng);
      plan_ms.push_back(t.planner.plan_time_ms);
      t.wall_stamp_ns = 1'000'000'000LL * (round + 1);
      info.receive_wall_ns = t.wall_stamp_ns + 2'000'000LL * (id + 1);  // 2..16 ms
      t.network.datagrams_dropped = 10u * static_cast<uint64_t>(round + 1);
      t.network.samples_rejected = 1;
      r.onTrajectory(t, info);
    }
  }
  protocol::NetworkStats own;
  own.datagrams_dropped = 5;
  r.setOwnNetwork(own);
  protocol::Event e;
  e.kind = protocol::EventKind::kCollisionObstacle;
  e.agent_id = 3;
  e.sim_time = e.end_time = 2.0;
  r.onEvent(e);
  r.onEvent(e);  // a duplicate
  e.end_time = 2.5;
  r.onEvent(e);  // its end
  e.kind = protocol::EventKind::kCollisionAgent;
  e.other_id = 4;
  e.sim_time = e.end_time = 3.0;
  r.onEvent(e);
  ASSERT_TRUE(r.finish(6.0).ok());

  const nlohmann::json s = readJson(f.dir.path() / "summary.json");
  const double mean = std::accumulate(plan_ms.begin(), plan_ms.end(), 0.0) / plan_ms.size();
  double var = 0.0;
  for (double x : plan_ms) var += (x - mean) * (x - mean);
  EXPECT_EQ(s["plans"], plan_ms.size());
  EXPECT_EQ(s["plan_failures"], 1);
  EXPECT_NEAR(s["t_plan_mean_ms"].get<double>(), mean, 1e-9);
  EXPECT_NEAR(s["t_plan_std_ms"].get<double>(), std::sqrt(var / plan_ms.size()), 1e-9);
  EXPECT_NEAR(s["message_age_mean_s"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(s["latency_p50_ms"].get<double>(), 9.0, 1e-6);  // median of 2, 4, ..., 16
  EXPECT_EQ(s["messages_dropped"], kAgents * (50 + 1) + 5);
  EXPECT_EQ(s["collisions_obstacle"], 1);
  EXPECT_EQ(s["collisions_agent"], 1);
  EXPECT_EQ(lines(f.dir.path() / "planning.csv").size(), 1u + 1u + plan_ms.size());
  EXPECT_EQ(lines(f.dir.path() / "events.jsonl").size(), 5u);  // the start record and 4 events
  const auto agents = lines(f.dir.path() / "agents.csv");
  EXPECT_EQ(agents.size(), 1u + kAgents);
  const auto network = lines(f.dir.path() / "network.csv");
  EXPECT_EQ(network.size(), 1u + kAgents + 1u);  // every agent and the recorder itself
}

TEST(RecorderTest, ReachedGoalFollowsAGoalChangeCommand) {
  Fixture f;
  Recorder& r = *f.recorder;
  r.onClock(tickAt(0.02), 0.0);
  protocol::Command change;
  change.kind = protocol::CommandKind::kGoalChange;
  change.sim_time = 1.0;
  change.goal = Eigen::Vector3d(30, 10, 2);
  r.onCommand(change, 0.0);
  // At the old goal at the end, one agent 0.4 m off: nobody reached the new one.
  r.onGroundTruth(formationAt(0.5, Eigen::Vector3d(30, 0, 2)), 0.5);
  r.onGroundTruth(formationAt(1.5, Eigen::Vector3d(30, 0, 2)), 1.5);
  EXPECT_EQ(r.summary().agents_reached_goal, 0);
  EXPECT_TRUE(r.goals().goalCenter().isApprox(change.goal));
  r.onGroundTruth(formationAt(2.0, change.goal, 5, Eigen::Vector3d(0, 0.4, 0)), 2.0);
  r.onGroundTruth(formationAt(2.1, change.goal, 6, Eigen::Vector3d(0.6, 0, 0)), 2.1);
  ASSERT_TRUE(r.finish(3.0).ok());
  const nlohmann::json s = readJson(f.dir.path() / "summary.json");
  EXPECT_EQ(s["agents_reached_goal"], kAgents - 1);
  const auto metrics = lines(f.dir.path() / "metrics.csv");
  EXPECT_NE(metrics.back().find(",30,10,2"), std::string::npos) << metrics.back();
}

TEST(RecorderTest, TickFlushesWithinThePeriodSoACrashLosesLessThanASecond) {
  Fixture f(2.0);
  Recorder& r = *f.recorder;
  for (int k = 1; k <= 100; ++k) {
    const double wall = 0.02 * k;  // real time: sim s = wall s
    r.onClock(tickAt(wall), wall);
    r.onGroundTruth(formationAt(wall, Eigen::Vector3d(0, 0, 2)), wall);
    ASSERT_TRUE(r.tick(wall).ok());
    // Every row older than one flush period is on disk.
    const auto rows = static_cast<int>(lines(f.dir.path() / "metrics.csv").size()) - 1;
    EXPECT_GE(rows, r.rows() - static_cast<int>(std::ceil(0.5 * 10.0)) - 1) << "at " << wall;
  }
  ASSERT_TRUE(r.tick(3.0).ok());  // a wall second later: progress and summary rewritten
  const nlohmann::json progress = readJson(f.dir.path() / "progress.json");
  EXPECT_NEAR(progress["sim_time_s"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(progress["real_time_factor"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(progress["e_dist"].get<double>(), 0.0, 1e-9);
  const nlohmann::json interim = readJson(f.dir.path() / "summary.json");  // before finish
  EXPECT_EQ(interim["final"], false);
  EXPECT_EQ(interim["agents"], kAgents);
}

// A flight fed in wall-second steps k = from..to (sim = wall): the formation moving to the goal,
// every agent's trajectory each step, a goal change, and collisions at steps 30 and 70.
void fly(Recorder& r, int from, int to, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ms(5.0, 50.0);
  protocol::AgentTrajectory t;
  t.trajectory = planning::Trajectory(0.0, Eigen::VectorXd::Constant(1, 2.0),
                                      planning::Coefficients::Zero(6, 3));
  protocol::ReceiveInfo info;
  for (int k = from; k <= to; ++k) {
    const double now = 0.1 * k;
    r.onClock(tickAt(now), now);
    if (k == 1) {
      protocol::Command change;
      change.seq = 1;
      change.kind = protocol::CommandKind::kGoalChange;
      change.sim_time = 5.0;
      change.goal = Eigen::Vector3d(20, 0, 2);
      r.onCommand(change, now);
    }
    r.onGroundTruth(formationAt(now, Eigen::Vector3d(2.0 * now, 0, 2), k % 7,
                                Eigen::Vector3d(0.1 * (k % 3), 0, 0)),
                    now);
    for (uint32_t id = 0; id < kAgents; ++id) {
      t.agent_id = id;
      t.seq = static_cast<uint32_t>(k * kAgents + id);
      t.stamp = now - 0.05;
      t.planner.status = (k + id) % 17 == 0 ? 4 : 0;
      t.planner.plan_time_ms = ms(rng);
      t.wall_stamp_ns = static_cast<int64_t>(k) * 100'000'000LL;
      info.receive_wall_ns = t.wall_stamp_ns + 1'000'000LL * (1 + (k + id) % 9);
      t.network.datagrams_received = 100u * static_cast<uint64_t>(k);
      t.network.datagrams_dropped = static_cast<uint64_t>(k);
      r.onTrajectory(t, info);
    }
    for (int at : {30, 70}) {
      if (k != at) continue;
      protocol::Event e;
      e.seq = static_cast<uint32_t>(at);
      e.kind = protocol::EventKind::kCollisionAgent;
      e.agent_id = 1;
      e.other_id = 2;
      e.sim_time = e.end_time = now;
      r.onEvent(e);
    }
    ASSERT_TRUE(r.tick(now).ok());
  }
}

TEST(RecorderTest, ARestartedRecorderAppendsAndTakesUpTheStatisticsOfItsFiles) {
  // Reference: one recorder that saw the flight but for steps 41-60 (when the other was down).
  Fixture whole;
  std::mt19937_64 rng_whole = flip_test::seededRng(7);
  fly(*whole.recorder, 1, 40, rng_whole);
  fly(*whole.recorder, 61, 100, rng_whole);
  protocol::NetworkStats own;
  own.datagrams_dropped = 8;
  whole.recorder->setOwnNetwork(own);
  ASSERT_TRUE(whole.recorder->finish(10.0).ok());

  // The same flight with a kill after step 40 and a restart at step 61.
  flip_test::TempDir dir("recorder_resume");
  RecorderParams params;
  params.run_dir = dir.path();
  params.rate_hz = 10.0;
  params.summary_period_s = 0.0;
  std::mt19937_64 rng = flip_test::seededRng(7);
  {
    auto first = Recorder::create(params, Eigen::Vector3d(30, 0, 2), cube());
    ASSERT_TRUE(first.ok());
    fly(**first, 1, 40, rng);
    own.datagrams_dropped = 5;
    (*first)->setOwnNetwork(own);
    ASSERT_TRUE((*first)->tick(4.6).ok());  // its last flush before the kill
  }
  // The kill interrupted two writes: half lines without a newline.
  std::ofstream(dir.path() / "metrics.csv", std::ios::app) << "4.1,4.1,ok,8,8";
  std::ofstream(dir.path() / "planning.csv", std::ios::app) << "4.1,3,";
  params.resume = true;
  auto second = Recorder::create(params, Eigen::Vector3d(30, 0, 2), cube());
  ASSERT_TRUE(second.ok()) << second.error().message;
  Recorder& r = **second;
  EXPECT_NE(r.resumeNote().find("40 rows"), std::string::npos) << r.resumeNote();
  EXPECT_EQ(r.summary().collisions_agent, 1);  // taken up from events.jsonl
  // The world's transient-local history comes again: the goal change and the first collision.
  protocol::Command change;
  change.seq = 1;
  change.kind = protocol::CommandKind::kGoalChange;
  change.sim_time = 5.0;
  change.goal = Eigen::Vector3d(20, 0, 2);
  r.onCommand(change, 6.0);
  protocol::Event again;
  again.seq = 30;
  again.kind = protocol::EventKind::kCollisionAgent;
  again.agent_id = 1;
  again.other_id = 2;
  again.sim_time = again.end_time = 3.0;
  r.onEvent(again);
  fly(r, 61, 100, rng);
  own.datagrams_dropped = 3;
  r.setOwnNetwork(own);
  ASSERT_TRUE(r.finish(10.0).ok());

  const nlohmann::json a = readJson(whole.dir.path() / "summary.json");
  const nlohmann::json b = readJson(dir.path() / "summary.json");
  for (const char* key :
       {"rows", "plans", "plan_failures", "collisions_agent", "collisions_obstacle",
        "agents_reached_goal", "messages_dropped", "network_processes"}) {
    EXPECT_EQ(b[key], a[key]) << key;
  }
  for (const char* key :
       {"e_dist_mean", "e_dist_normal_mean", "e_dist_final", "t_plan_mean_ms", "t_plan_std_ms",
        "message_age_mean_s", "latency_p50_ms", "latency_p99_ms", "min_agent_distance_m",
        "sim_duration_s", "wall_duration_s", "real_time_factor"}) {
    ASSERT_TRUE(a[key].is_number() && b[key].is_number()) << key;
    EXPECT_NEAR(b[key].get<double>(), a[key].get<double>(), 1e-9) << key;
  }
  EXPECT_EQ(a["recorder_restarts"], 0);
  EXPECT_EQ(b["recorder_restarts"], 1);
  EXPECT_NEAR(b["recorder_gap_s"].get<double>(), 6.1 - 4.0, 1e-9);  // last row 4.0, next 6.1

  // Whole files: one header, every row complete, nothing recorded twice.
  const auto metrics = lines(dir.path() / "metrics.csv");
  EXPECT_EQ(metrics, lines(whole.dir.path() / "metrics.csv"));
  const auto planning = lines(dir.path() / "planning.csv");
  EXPECT_EQ(planning.size(), lines(whole.dir.path() / "planning.csv").size());
  for (const std::string& line : planning) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 15) << line;
  }
  int collision_lines = 0, command_lines = 0, restarted = 0, resumed = 0;
  for (const std::string& line : lines(dir.path() / "events.jsonl")) {
    const nlohmann::json j = nlohmann::json::parse(line);
    collision_lines += j.value("kind", "") == "collision_agent" ? 1 : 0;
    command_lines += j.value("type", "") == "command" ? 1 : 0;
    restarted += j.value("record", "") == "restarted" ? 1 : 0;
    resumed += j.value("record", "") == "resumed" ? 1 : 0;
  }
  EXPECT_EQ(collision_lines, 2);
  EXPECT_EQ(command_lines, 1);
  EXPECT_EQ(restarted, 1);
  EXPECT_EQ(resumed, 1);
}

TEST(RecorderTest, AWorldRestartIsAGroundTruthGapAndTrajectoriesMeanwhileHaveNoAge) {
  Fixture f;
  Recorder& r = *f.recorder;
  protocol::AgentTrajectory t;
  t.trajectory = planning::Trajectory(0.0, Eigen::VectorXd::Constant(1, 2.0),
                                      planning::Coefficients::Zero(6, 3));
  protocol::ReceiveInfo info;
  uint32_t seq = 0;
  const auto trajectoryAt = [&](double stamp) {
    t.seq = ++seq;
    t.stamp = stamp;
    r.onTrajectory(t, info);
  };
  for (int k = 1; k <= 50; ++k) {  // 1 s of flight, trajectories 0.1 s old
    const double now = 0.02 * k;
    r.onClock(tickAt(now), now);
    r.onGroundTruth(formationAt(now, Eigen::Vector3d(0, 0, 2)), now);
    if (k % 10 == 0) trajectoryAt(now - 0.1);
  }
  // The world is down from wall 1 s to 5 s; the agents fly on and keep publishing.
  for (int k = 1; k <= 8; ++k) {
    ASSERT_TRUE(r.tick(1.0 + 0.5 * k).ok());
    // Stamped on the agents' own clocks, ahead of the recorder's, once it is 1 s silent.
    if (k >= 2) trajectoryAt(1.0 + 0.5 * k);
  }
  for (int k = 0; k < 50; ++k) {  // the new world goes on at 5 s
    const double now = 5.0 + 0.02 * k;
    r.onClock(tickAt(now), now);
    r.onGroundTruth(formationAt(now, Eigen::Vector3d(0, 0, 2)), now);
  }
  trajectoryAt(5.88);  // at 5.98: 0.1 s old
  ASSERT_TRUE(r.finish(6.0).ok());
  const RunSummary s = r.summary();
  EXPECT_NEAR(s.ground_truth_gap_s, 5.0 - 1.0, 1e-9);
  EXPECT_NEAR(s.message_age_mean_s, 0.1, 1e-9) << "the silent clock's trajectories have no age";
  EXPECT_EQ(s.recorder_restarts, 0);
}

TEST(RecorderTest, ResumeRefusesAFileOfAnotherFormat) {
  flip_test::TempDir dir("recorder_resume");
  std::ofstream(dir.path() / "metrics.csv") << "time,x,y\n1,2,3\n";
  RecorderParams params;
  params.run_dir = dir.path();
  params.resume = true;
  const auto r = Recorder::create(params, Eigen::Vector3d(30, 0, 2), cube());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("metrics.csv: cannot append: its first line is not the header"),
            std::string::npos)
      << r.error().message;
  EXPECT_EQ(lines(dir.path() / "metrics.csv").size(), 2u);  // left as it was
}

TEST(RecorderTest, RefusesBadParametersAndAnUnwritableDirectory) {
  RecorderParams params;
  params.run_dir = "/nonexistent/flip/run";
  EXPECT_FALSE(Recorder::create(params, Eigen::Vector3d::Zero(), cube()).ok());
  flip_test::TempDir dir("recorder");
  params.run_dir = dir.path();
  params.rate_hz = 0.0;
  EXPECT_FALSE(Recorder::create(params, Eigen::Vector3d::Zero(), cube()).ok());
  params.rate_hz = 10.0;
  params.flush_period_s = 2.0;
  EXPECT_FALSE(Recorder::create(params, Eigen::Vector3d::Zero(), cube()).ok());
  params.flush_period_s = 0.5;
  EXPECT_FALSE(Recorder::create(params, Eigen::Vector3d::Zero(), Eigen::Matrix3Xd(3, 0)).ok());
}

TEST(RecorderTest, RejectsAMapThatIsNotAnOctree) {
  Fixture f;
  protocol::ObstacleMap map;
  map.octomap_binary = {1, 2, 3, 4};
  const Status s = f.recorder->onMap(map);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("map message"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace flip::recorder
