// Multi-process flights through the real launcher (`./flip run`): what a user would check after
// a run — every agent was its own OS process, everyone reached the goal, nothing collided, the
// formation held, the run directory is complete, hostile or lost traffic was counted, and a DDS
// reader of another vendor (Cyclone DDS) reads the run's trajectories.
#include <gtest/gtest.h>

#include "flip/protocol/run_layout.hpp"
#include "flip_test/child_process.hpp"
#include "flip_test/cyclone_probe.hpp"
#include "flip_test/temp_dir.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// e_dist bounds (m, desired-formation units). The in-process check gives 0.03-0.08 for 20 agents
// (docs/planner.md) and the first multi-process flights 0.04; the paper reports 0.37 for 20
// agents. 0.3 catches a formation that falls apart (a broken swarm scores > 1) with room for
// scheduling noise on a loaded 2-core machine. The lossy flight (20 % loss, 100 ms latency on every
// link) gets 0.5, the paper's bar for a degraded swarm.
constexpr double kNominalEdistBound = 0.3;
constexpr double kLossyEdistBound = 0.5;
// With abnormal agents rejoining the formation from wherever their fault left them (faults20): a
// safety flight; the formation targets are the quality benchmark's (docs/benchmarks.md).
constexpr double kFaultsEdistBound = 1.0;

using flip::testing::ChildProcess;

// The launcher gets 30 s to tear its run down when a test gives up on it (its agents die with it:
// they have PR_SET_PDEATHSIG).
constexpr auto kLauncherGrace = std::chrono::seconds(30);

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

json readJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// Rows after the header of a CSV file.
size_t csvRows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  size_t rows = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    if (!line.empty()) ++rows;
  }
  return rows;
}

bool alive(pid_t pid) { return kill(pid, 0) == 0; }

// The checks every successful flight must pass. `normal` is the number of agents without a fault
// at the end (-1: all of them); every one of those must be at its goal.
// `agent_processes`: agent processes the run started (-1: one per agent; restarts add one each).
void checkCompleteRun(const fs::path& run, int agents, double edist_bound, int normal = -1,
                      int agent_processes = -1) {
  for (const char* f :
       {"scenario.yaml", "ready.json", "progress.json", "summary.json", "processes.json",
        "metrics.csv", "positions.csv", "planning.csv", "network.csv", "events.jsonl"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  EXPECT_GT(csvRows(run / "metrics.csv"), 50u);  // >= 5 sim seconds at 10 Hz
  EXPECT_GT(csvRows(run / "positions.csv"), 50u);
  EXPECT_GE(csvRows(run / "planning.csv"), static_cast<size_t>(agents) * 5);

  const json summary = readJson(run / "summary.json");
  ASSERT_TRUE(summary.is_object()) << "summary.json does not parse";
  EXPECT_EQ(summary.value("agents", -1), agents);
  EXPECT_EQ(summary.value("normal_agents", -1), normal < 0 ? agents : normal);
  EXPECT_EQ(summary.value("agents_reached_goal", -1), normal < 0 ? agents : normal);
  EXPECT_EQ(summary.value("collisions_obstacle", -1), 0);
  EXPECT_EQ(summary.value("collisions_agent", -1), 0);
  EXPECT_EQ(summary.value("processes_crashed", -1), 0);
  EXPECT_LT(summary.value("e_dist_normal_mean", 1e9), edist_bound);
  EXPECT_GT(summary.value("sim_duration_s", 0.0), 10.0);

  // One distinct OS process per agent, all ended now.
  const json processes = readJson(run / "processes.json");
  ASSERT_TRUE(processes.contains("processes"));
  std::set<int> agent_pids;
  for (const json& p : processes["processes"]) {
    const std::string name = p.value("name", "");
    const int pid = p.value("pid", -1);
    EXPECT_NE(p.value("state", ""), "crashed") << name;
    EXPECT_NE(p.value("state", ""), "killed") << name;
    EXPECT_FALSE(alive(pid)) << name << " pid " << pid << " survived the run";
    if (name.rfind("agent_", 0) == 0) agent_pids.insert(pid);
  }
  EXPECT_EQ(agent_pids.size(), static_cast<size_t>(agent_processes < 0 ? agents : agent_processes));
}

// Every row of a CSV file has `columns` fields and the sim times (column 0) never go back:
// nothing half-written or written twice by a restarted recorder.
void expectWholeTimeOrderedRows(const fs::path& file, size_t columns) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  double last = -1.0;
  size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    ASSERT_EQ(static_cast<size_t>(std::count(line.begin(), line.end(), ',')) + 1, columns)
        << file << " row " << rows << ": " << line;
    const double t = std::stod(line.substr(0, line.find(',')));
    if (std::isnan(t)) continue;  // a trajectory before the recorder saw the clock
    ASSERT_GE(t, last) << file << " row " << rows << " goes back in time";
    last = t;
  }
  EXPECT_GT(rows, 0u) << file;
}

// Sim time of the first agent_up event of `agent` at or after `after_s`, or -1.
double firstUpAfter(const fs::path& run, int agent, double after_s) {
  std::ifstream events(run / "events.jsonl");
  std::string line;
  while (std::getline(events, line)) {
    const json e = json::parse(line, nullptr, false);
    if (e.value("kind", "") == "agent_up" && e.value("agent", -1) == agent &&
        e.value("sim_time", -1.0) >= after_s) {
      return e.value("sim_time", -1.0);
    }
  }
  return -1.0;
}

TEST(FlightTest, Smoke20FliesTwentyAgentProcessesToTheGoalInFormation) {
  const flip_test::TempDir temp("flight_smoke20");
  const fs::path run = temp / "run";
  ChildProcess launcher({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml",
                         "--out", run.string(), "--quiet"},
                        {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  checkCompleteRun(run, 20, kNominalEdistBound);
  const json summary = readJson(run / "summary.json");
  EXPECT_EQ(summary.value("messages_dropped", -1), 0);  // no impairment configured
}

TEST(FlightTest, Smoke20LossyArrivesAndTheRecorderShowsTheDrops) {
  const flip_test::TempDir temp("flight_lossy");
  const fs::path run = temp / "run";
  ChildProcess launcher(
      {FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20_lossy.yaml", "--out",
       run.string(), "--quiet"},
      {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  checkCompleteRun(run, 20, kLossyEdistBound);
  const json summary = readJson(run / "summary.json");
  EXPECT_GT(summary.value("messages_dropped", 0), 1000);  // 20 % of thousands of datagrams
  EXPECT_GT(summary.value("messages_delayed", 0), 1000);
  EXPECT_GT(summary.value("latency_p50_ms", 0.0), 90.0);  // the 100 ms emulated latency shows
}

// Three abnormal agents in the formation's way (faults20: one hovers from 6 s, one wanders until
// 25 s, one drifts from 8 s to 20 s): nobody may touch them, and the normal agents arrive.
TEST(FlightTest, NormalAgentsFlyAroundHoveringWanderingAndDriftingAgentsWithoutACollision) {
  const flip_test::TempDir temp("flight_faults");
  const fs::path run = temp / "run";
  ChildProcess launcher({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/faults20.yaml",
                         "--out", run.string(), "--quiet"},
                        {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  // The hovering agent stays abnormal to the end; the other two are normal again by then.
  checkCompleteRun(run, 20, kFaultsEdistBound, 19);
}

// The launcher SIGKILLs agents 3 and 11 at 8 s and starts agent 3 again at 13 s; agent 16 joins
// late at 6 s (process_faults20). A scheduled kill is not a failure; the others avoid the killed
// bodies; the restarted and the late agent rejoin and reach the goal.
TEST(FlightTest, KilledRestartedAndLateAgentsLeaveTheSwarmSafeAndRejoinIt) {
  const flip_test::TempDir temp("flight_process_faults");
  const fs::path run = temp / "run";
  ChildProcess launcher(
      {FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/process_faults20.yaml", "--out",
       run.string(), "--quiet"},
      {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  // Agent 11 stays dead (abnormal, no goal); 20 agents + agent 3's second process.
  checkCompleteRun(run, 20, kFaultsEdistBound, 19, 21);
  const json summary = readJson(run / "summary.json");
  EXPECT_EQ(summary.value("processes_killed_as_scheduled", -1), 2);
  EXPECT_EQ(summary.value("processes_started_in_flight", -1), 2);
  const double restart_up = firstUpAfter(run, 3, 13.0);
  const double late_up = firstUpAfter(run, 16, 6.0);
  ASSERT_GT(restart_up, 0.0) << "the restarted agent 3 was never heard";
  ASSERT_GT(late_up, 0.0) << "the late agent 16 was never heard";
  // The target is 5 s; a new process is heard within one announcement period of its peers
  // (10 s, docs/dds.md), which is what this bounds (docs/resilience.md has the spread).
  EXPECT_LT(restart_up - 13.0, 12.0);
  EXPECT_LT(late_up - 6.0, 12.0);
  EXPECT_LT(firstUpAfter(run, 11, 8.0), 0.0) << "agent 11 was killed for good";
}

// The recorder killed from 10 to 16 s and the world from 20 to 24 s (restarts20): the swarm flies
// on (on its own clocks while no world runs), nobody collides, everyone arrives, and the record
// stays whole: the successors append to the same files and take up the statistics.
TEST(FlightTest, TheWorldAndTheRecorderRestartMidFlightAndTheRecordStaysWhole) {
  const flip_test::TempDir temp("flight_restarts");
  const fs::path run = temp / "run";
  ChildProcess launcher(
      {FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/restarts20.yaml", "--out",
       run.string(), "--quiet"},
      {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  checkCompleteRun(run, 20, kFaultsEdistBound, 20, 20);
  const json summary = readJson(run / "summary.json");
  EXPECT_EQ(summary.value("processes_killed_as_scheduled", -1), 2);
  EXPECT_EQ(summary.value("processes_started_in_flight", -1), 2);
  // The world was down from 20 to 24 s (and its successor needs a second or two to hear the
  // swarm): the swarm flew on, unobserved, and the new world took up its checkpoint.
  const double world_gap = summary.value("ground_truth_gap_s", -1.0);
  EXPECT_GE(world_gap, 4.0 - 0.5);
  EXPECT_LT(world_gap, 4.0 + 12.0);  // a new world hears the swarm within an announcement period
  const std::string world2 = slurp(run / "logs" / "world.2.log");
  EXPECT_NE(world2.find("resumed from"), std::string::npos) << world2;
  // The recorder was down from 10 to 16 s: its successor appended to the same files.
  EXPECT_EQ(summary.value("recorder_restarts", -1), 1);
  const double gap = summary.value("recorder_gap_s", -1.0);
  EXPECT_GE(gap, 6.0 - 0.5) << "the rows of the recorder's absence cannot exist";
  EXPECT_LT(gap, 6.0 + 12.0) << "the restarted recorder took too long to write rows again";
  expectWholeTimeOrderedRows(run / "metrics.csv", 21);
  expectWholeTimeOrderedRows(run / "planning.csv", 16);
}

// Rows of metrics.csv as (sim_time_s, e_dist_normal).
std::vector<std::pair<double, double>> edistNormalSeries(const fs::path& run) {
  std::ifstream in(run / "metrics.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) header.push_back(f);
  }
  const auto column = [&header](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t t_col = column("sim_time_s");
  const size_t e_col = column("e_dist_normal");
  std::vector<std::pair<double, double>> series;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<std::string> row;
    std::string f;
    while (std::getline(fields, f, ',')) row.push_back(f);
    if (row.size() > std::max(t_col, e_col) && !row[e_col].empty()) {
      series.emplace_back(std::stod(row[t_col]), std::stod(row[e_col]));
    }
  }
  return series;
}

// Half the swarm cut off from the other half for 5 s (partition20): nobody collides, everyone
// arrives, and the formation re-converges (e_dist below 0.1 again) within 15 s of the end.
TEST(FlightTest, APartitionOfHalfTheSwarmForFiveSecondsIsSafeAndTheFormationReconverges) {
  const flip_test::TempDir temp("flight_partition");
  const fs::path run = temp / "run";
  ChildProcess launcher(
      {FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/partition20.yaml", "--out",
       run.string(), "--quiet"},
      {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  checkCompleteRun(run, 20, kFaultsEdistBound);
  EXPECT_GT(readJson(run / "summary.json").value("messages_dropped", 0), 500);
  double worst_during = 0.0;
  double reconverged_at = -1.0;  // first time after the cut's end with e_dist below 0.1
  for (const auto& [t, e] : edistNormalSeries(run)) {
    if (t >= 8.0 && t < 13.0) worst_during = std::max(worst_during, e);
    if (t >= 13.0 && e < 0.1 && reconverged_at < 0.0 && worst_during > 0.1) reconverged_at = t;
  }
  EXPECT_GT(worst_during, 0.1) << "the partition left no trace: was it applied?";
  EXPECT_GT(reconverged_at, 0.0) << "the formation did not re-converge";
  EXPECT_LT(reconverged_at - 13.0, 15.0);
  EXPECT_LT(readJson(run / "summary.json").value("e_dist_normal_final", 1.0), 0.1);
}

// Everything agent 7 sends is lost for 8 s of its flight: the others hold it where its last
// trajectory ends, with a growing margin, while it keeps flying among them. Nobody collides, and
// it counts as at its goal although the world flagged it down meanwhile.
TEST(FlightTest, AnAgentWhoseBroadcastsAreCutIsStillAvoided) {
  const flip_test::TempDir temp("flight_cut");
  const fs::path run = temp / "run";
  ChildProcess launcher({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml",
                         "--out", run.string(), "--quiet", "--set",
                         "network.links=[{from: 7, to: '*', loss: 1, from_s: 6, until_s: 14}]"},
                        {}, kLauncherGrace);
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  checkCompleteRun(run, 20, kNominalEdistBound);
  // The recorder listens like any agent: it heard agent 7 before and after the cut, never during
  // it. (The world still did: it simulates the agents' bodies, whose links are never impaired.)
  std::ifstream planning(run / "planning.csv");
  std::string line;
  ASSERT_TRUE(std::getline(planning, line));  // header: sim_time_s,agent,seq,stamp_s,...
  int before = 0;
  int during = 0;
  int after = 0;
  while (std::getline(planning, line)) {
    std::istringstream fields(line);
    std::string sim_time, agent, seq, stamp;
    std::getline(fields, sim_time, ',');
    std::getline(fields, agent, ',');
    std::getline(fields, seq, ',');
    std::getline(fields, stamp, ',');
    if (agent != "7") continue;
    const double received = std::stod(sim_time);
    if (received < 6.0) ++before;
    if (received >= 6.5 && received < 14.0) ++during;
    if (received >= 14.5) ++after;
  }
  EXPECT_GT(before, 0);
  EXPECT_EQ(during, 0);
  EXPECT_GT(after, 0);
}

// This flight also runs the static endpoint discovery (the catalogue auto picks from 80 agents up),
// so CI flies both protocols with 20 processes; the hostile tool joins with the run's protocol.
TEST(FlightTest, HostileTrajectoriesAreDroppedAndCountedWhileTheSwarmFlies) {
  const flip_test::TempDir temp("flight_hostile");
  const fs::path run = temp / "run";
  ChildProcess launcher(
      {FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml", "--out",
       run.string(), "--quiet", "--set", "network.endpoint_discovery=static"},
      {}, kLauncherGrace);
  // Wait until the swarm is flying, then learn the run's domain.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(run / "ready.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(fs::exists(run / "ready.json"));
  const json processes = readJson(run / "processes.json");
  const int domain = processes.value("domain_id", -1);
  ASSERT_GE(domain, 0);
  const int agents = 20;
  ChildProcess hostile({FLIP_HOSTILE_BIN, "--domain", std::to_string(domain), "--index",
                        std::to_string(agents + 2), "--count", std::to_string(agents + 4),
                        "--agents", std::to_string(agents), "--impersonate", "5", "--duration", "8",
                        "--rate", "20", "--endpoint-discovery", "static"});
  const auto hostile_exit = hostile.waitExit(std::chrono::seconds(60));
  ASSERT_TRUE(hostile_exit);
  EXPECT_EQ(hostile_exit->code, 0) << hostile_exit->describe();
  const auto launched = launcher.waitExit(std::chrono::seconds(300));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  checkCompleteRun(run, agents, kNominalEdistBound);
  const json summary = readJson(run / "summary.json");
  EXPECT_GT(summary.value("samples_rejected", 0), 0);
  std::ifstream scenario_copy(run / "scenario.yaml");
  const std::string flown((std::istreambuf_iterator<char>(scenario_copy)),
                          std::istreambuf_iterator<char>());
  EXPECT_NE(flown.find("endpoint_discovery: static"), std::string::npos);
}

// Another vendor reads a normal run: Debian's Cyclone DDS (tools/cyclone_probe), given the run's
// domain, FLIP's port layout and the run's participants as unicast peers, discovers the agents'
// trajectory writers with SEDP (`auto` below 80 agents) and receives every agent's samples, while
// the swarm still flies to its goal.
TEST(FlightTest, ACycloneDdsReaderReceivesEveryAgentsTrajectoriesFromANormalRun) {
  const flip_test::TempDir temp("flight_cyclone");
  const fs::path run = temp / "run";
  constexpr int kAgents = 4;
  ChildProcess launcher({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml",
                         "--agents", std::to_string(kAgents), "--out", run.string(), "--quiet"},
                        {}, kLauncherGrace);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(run / "ready.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(fs::exists(run / "ready.json")) << "the swarm never became ready";
  const int domain = readJson(run / "processes.json").value("domain_id", -1);
  ASSERT_GE(domain, 0);
  const uint32_t participants = flip::protocol::RunLayout{kAgents}.participantCount();

  const flip_test::CycloneProbeRun probe = flip_test::runCycloneProbe(
      FLIP_CYCLONE_PROBE_BIN, domain, participants, 5, temp / "cyclone_probe.log");
  ASSERT_TRUE(probe.exit) << "flip_cyclone_probe did not end";
  EXPECT_EQ(probe.exit->code, 0) << probe.exit->describe() << "\n" << probe.output;
  const json seen = json::parse(probe.json_line, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(seen.is_object()) << "no JSON line from flip_cyclone_probe:\n" << probe.output;
  EXPECT_GT(seen.value("samples", -1), 0) << probe.json_line;
  EXPECT_EQ(seen.value("agents", -1), kAgents) << probe.json_line;
  EXPECT_EQ(seen.value("matched_writers", -1), kAgents) << probe.json_line;

  const auto launched = launcher.waitExit(std::chrono::seconds(240));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  const json summary = readJson(run / "summary.json");
  ASSERT_TRUE(summary.is_object()) << "summary.json does not parse";
  EXPECT_EQ(summary.value("agents_reached_goal", -1), kAgents);
  EXPECT_EQ(summary.value("collisions_agent", -1), 0);
  EXPECT_EQ(summary.value("collisions_obstacle", -1), 0);
  EXPECT_EQ(summary.value("processes_crashed", -1), 0);
}

}  // namespace
