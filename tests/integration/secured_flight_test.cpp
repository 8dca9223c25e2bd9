// A secured multi-process flight through the real launcher (`./flip run --secure`): the swarm
// authenticates, flies to the goal, and an outsider gets nothing in or out. A plain participant
// and one with a certificate from another CA (its own permissions let it publish commands) read
// no trajectory and their commands never reach an agent, while the run's own tool identity
// reads trajectories in the same window (so the zero is security's, not a broken reader).
// The outsiders' commands send the swarm elsewhere: the swarm must still reach its goal. Another
// vendor's reader (Cyclone DDS, tools/cyclone_probe) sees the run's participants and reads nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "flip/participant_setup/participant_setup.hpp"
#include "flip/security/run_pki.hpp"
#include "flip/transport/participant.hpp"
#include "flip_test/child_process.hpp"
#include "flip_test/cyclone_probe.hpp"
#include "flip_test/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using flip::testing::ChildProcess;
namespace transport = flip::transport;
namespace protocol = flip::protocol;

constexpr int kAgents = 5;

json readJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// Participant `index` of a layout with two extra slots beyond the run's (the intruders').
transport::ParticipantConfig outsiderConfig(uint32_t domain, uint32_t index) {
  const protocol::RunLayout layout{kAgents};
  transport::ParticipantConfig c;
  c.domain_id = domain;
  c.participant_index = index;
  c.participant_count = layout.participantCount() + 2;
  c.agent_count = kAgents;
  c.name = "flip_outsider_" + std::to_string(index);
  return c;
}

std::unique_ptr<transport::Participant> make(const transport::ParticipantConfig& c) {
  auto p = transport::Participant::create(c);
  if (!p) {
    ADD_FAILURE() << p.error().message;
    return nullptr;
  }
  return std::move(p).value();
}

// Send every agent back behind the start, now: an agent that took it would miss the goal. The
// goal is one the world never sends, so the recorder's log tells whether anyone got it.
const Eigen::Vector3d kHijackGoal(-40.0, 7.0, 2.5);
protocol::Command hijackCommand(uint32_t seq) {
  protocol::Command c;
  c.seq = seq;
  c.kind = protocol::CommandKind::kGoalChange;
  c.sim_time = 0.0;
  c.target = protocol::kNoAgent;
  c.goal = kHijackGoal;
  return c;
}

struct Outsider {
  std::unique_ptr<transport::Participant> participant;
  std::unique_ptr<transport::Reader<protocol::AgentTrajectory>> trajectories;
  std::unique_ptr<transport::Writer<protocol::Command>> commands;
};

// `claimed` is the participant index its GUID prefix claims (a plain participant can claim any).
Outsider outsider(const transport::ParticipantConfig& c, uint32_t claimed) {
  Outsider o;
  auto p = transport::Participant::createClaiming(c, claimed);
  EXPECT_TRUE(p) << p.error().message;
  if (p) o.participant = std::move(p).value();
  if (!o.participant) return o;
  auto reader = o.participant->createReader<protocol::AgentTrajectory>();
  EXPECT_TRUE(reader) << reader.error().message;
  if (reader) o.trajectories = std::move(*reader);
  auto writer = o.participant->createWriter<protocol::Command>();
  EXPECT_TRUE(writer) << writer.error().message;  // its own permissions allow it: a real attempt
  if (writer) o.commands = std::move(*writer);
  return o;
}

// Reads events.jsonl: the commands the recorder logged, and how many sent the swarm to `goal`.
std::pair<int, int> loggedCommands(const fs::path& run, const json& goal) {
  std::ifstream events(run / "events.jsonl");
  std::string line;
  int commands = 0;
  int to_goal = 0;
  while (std::getline(events, line)) {
    const json e = json::parse(line, nullptr, false);
    if (!e.is_object() || e.value("type", "") != "command") continue;
    ++commands;
    if (e.contains("goal") && e["goal"] == goal) ++to_goal;
  }
  return {commands, to_goal};
}

// Each agent's last x position in positions.csv (sim_time_s,agent,x,...).
std::map<int, double> finalX(const fs::path& run) {
  std::ifstream in(run / "positions.csv");
  std::string line;
  std::getline(in, line);  // header
  std::map<int, double> last;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string time, agent, x;
    if (std::getline(row, time, ',') && std::getline(row, agent, ',') &&
        std::getline(row, x, ',')) {
      last[std::stoi(agent)] = std::stod(x);
    }
  }
  return last;
}

TEST(SecuredFlightTest, ASecuredSwarmFliesWithItsDefaultStaticCatalogue) {
  const flip_test::TempDir temp("flight_secured_static");
  const fs::path run = temp / "run";
  ChildProcess launcher({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml",
                         "--agents", "4", "--secure", "--out", run.string(), "--quiet"},
                        {}, std::chrono::seconds(30));
  const auto launched = launcher.waitExit(std::chrono::seconds(240));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  const json summary = readJson(run / "summary.json");
  ASSERT_TRUE(summary.is_object()) << "summary.json does not parse";
  EXPECT_EQ(summary.value("agents_reached_goal", -1), 4);
  EXPECT_EQ(summary.value("collisions_agent", -1), 0);
  EXPECT_EQ(summary.value("collisions_obstacle", -1), 0);
  EXPECT_EQ(summary.value("processes_crashed", -1), 0);
  std::ifstream scenario_copy(run / "scenario.yaml");
  const std::string flown((std::istreambuf_iterator<char>(scenario_copy)),
                          std::istreambuf_iterator<char>());
  EXPECT_NE(flown.find("security: true"), std::string::npos);
  EXPECT_TRUE(fs::exists(flip::security::SecurityDir::ofRun(run).governance()));
}

// `flip run smoke20.yaml --agents N --secure` with SEDP, so that any participant could match the
// run's endpoints but for security (a static catalogue would leave out participants outside the
// run's layout by itself).
ChildProcess launchSecuredSmoke(const fs::path& run, int agents) {
  return ChildProcess({FLIP_LAUNCH_BIN, "run", std::string(FLIP_SCENARIO_DIR) + "/smoke20.yaml",
                       "--agents", std::to_string(agents), "--secure", "--set",
                       "network.endpoint_discovery=simple", "--out", run.string(), "--quiet"},
                      {}, std::chrono::seconds(30));
}

// The run's DDS domain once it is ready (ready.json), or -1 if it is not by `deadline`.
int readyDomain(const fs::path& run, std::chrono::steady_clock::time_point deadline) {
  while (!fs::exists(run / "ready.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (!fs::exists(run / "ready.json")) return -1;
  return readJson(run / "processes.json").value("domain_id", -1);
}

TEST(SecuredFlightTest, ASecuredSwarmFliesAndOutsidersNeitherReadNorCommandIt) {
  const flip_test::TempDir temp("flight_secured");
  const fs::path run = temp / "run";
  ChildProcess launcher = launchSecuredSmoke(run, kAgents);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  const int domain = readyDomain(run, deadline);
  ASSERT_GE(domain, 0) << "the secured swarm never became ready";
  const auto d = static_cast<uint32_t>(domain);
  const protocol::RunLayout layout{kAgents};

  // The run's own observer identity: the control.
  transport::ParticipantConfig tool = outsiderConfig(d, layout.toolIndex(0));
  auto tool_security = flip::participant_setup::securityConfigFor(
      flip::security::SecurityDir::ofRun(run), "flip_tool_0", kAgents);
  ASSERT_TRUE(tool_security) << tool_security.error().message;
  tool.security = std::move(*tool_security);
  auto observer = make(tool);
  ASSERT_TRUE(observer);
  auto watched = std::move(observer->createReader<protocol::AgentTrajectory>()).value();
  EXPECT_FALSE(observer->createWriter<protocol::Command>());  // an observer only reads

  // A plain participant that claims to be the world (a plain run would take its commands), and
  // the world of another CA: same subject as the run's world, so only the CA tells them apart.
  Outsider plain = outsider(outsiderConfig(d, layout.participantCount()), layout.worldIndex());
  const flip::security::SecurityDir other(temp / "other_ca");
  const flip::Status made =
      flip::security::createRunPki(other, flip::participant_setup::runIdentities(kAgents), d);
  ASSERT_TRUE(made) << made.error().message;
  transport::ParticipantConfig foreign_config = outsiderConfig(d, layout.participantCount() + 1);
  auto foreign_security = flip::participant_setup::securityConfigFor(other, "flip_world", kAgents);
  ASSERT_TRUE(foreign_security) << foreign_security.error().message;
  foreign_config.security = std::move(*foreign_security);
  Outsider foreign = outsider(foreign_config, foreign_config.participant_index);
  ASSERT_TRUE(plain.trajectories && plain.commands && foreign.trajectories && foreign.commands);

  std::vector<protocol::AgentTrajectory> seen;
  std::vector<protocol::AgentTrajectory> stolen;
  uint32_t seq = 1;
  const auto start = std::chrono::steady_clock::now();
  // At least 8 s of attempts, until the control has read trajectories (at most 30 s).
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(30) &&
         (std::chrono::steady_clock::now() - start < std::chrono::seconds(8) || seen.size() < 5)) {
    EXPECT_TRUE(plain.commands->publish(hijackCommand(seq)).ok());
    EXPECT_TRUE(foreign.commands->publish(hijackCommand(seq)).ok());
    ++seq;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    watched->take(seen);
    plain.trajectories->take(stolen);
    foreign.trajectories->take(stolen);
  }
  EXPECT_GE(seen.size(), 5u) << "the run's own observer identity read too little";
  EXPECT_TRUE(stolen.empty()) << stolen.size() << " trajectories reached an outsider";
  EXPECT_EQ(plain.trajectories->counts().accepted, 0u);
  EXPECT_EQ(foreign.trajectories->counts().accepted, 0u);

  const auto launched = launcher.waitExit(std::chrono::seconds(240));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  const json summary = readJson(run / "summary.json");
  ASSERT_TRUE(summary.is_object()) << "summary.json does not parse";
  EXPECT_EQ(summary.value("agents_reached_goal", -1), kAgents);
  // Nobody obeyed the hijack: every agent ended at the scenario's goal (x = 30), not at x = -40
  // (where the same outsiders send a plain run's swarm).
  const std::map<int, double> ended = finalX(run);
  EXPECT_EQ(ended.size(), static_cast<size_t>(kAgents));
  for (const auto& [agent, x] : ended) EXPECT_GT(x, 25.0) << "agent " << agent;
  EXPECT_EQ(summary.value("collisions_agent", -1), 0);
  EXPECT_EQ(summary.value("collisions_obstacle", -1), 0);
  EXPECT_EQ(summary.value("processes_crashed", -1), 0);
  // The recorder (which subscribes commands) saw the world's commands and never the hijack.
  const auto [commands, hijacks] =
      loggedCommands(run, json::array({kHijackGoal.x(), kHijackGoal.y(), kHijackGoal.z()}));
  EXPECT_GE(commands, 1);  // the world's start
  EXPECT_EQ(hijacks, 0);
  // The keys stayed the owner's.
  const auto key = flip::security::SecurityDir::ofRun(run).identity("flip_agent_0").private_key;
  EXPECT_EQ(fs::status(key).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
}

// progress.json's sim time (s), or -1 before the world starts the clock (the recorder replaces
// the file whole, by rename).
double simTime(const fs::path& run) {
  const json progress = readJson(run / "progress.json");
  if (!progress.is_object() || !progress.value("started", false)) return -1.0;
  return progress.value("sim_time_s", -1.0);
}

// Debian's Cyclone DDS with the run's domain, ports and peers, and no security of its own: the
// same probe that reads a plain run's trajectories
// (FlightTest.ACycloneDdsReaderReceivesEveryAgentsTrajectoriesFromANormalRun) discovers the
// secured run's participants (SPDP stays plain) and receives nothing while the swarm flies. SEDP,
// as with the plain run: under the static catalogue a foreign reader would match nothing anyway.
TEST(SecuredFlightTest, ACycloneDdsReaderSeesTheSecuredRunsParticipantsButReadsNothing) {
  const flip_test::TempDir temp("flight_secured_cyclone");
  const fs::path run = temp / "run";
  constexpr int kProbedAgents = 4;
  ChildProcess launcher = launchSecuredSmoke(run, kProbedAgents);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  const int domain = readyDomain(run, deadline);
  ASSERT_GE(domain, 0) << "the secured swarm never became ready";
  const protocol::RunLayout layout{kProbedAgents};

  // The recorder reports the running clock about once a second after the start.
  while (simTime(run) < 0.0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const double flying_from = simTime(run);
  ASSERT_GE(flying_from, 0.0) << "the secured swarm never started flying";
  const flip_test::CycloneProbeRun probe = flip_test::runCycloneProbe(
      FLIP_CYCLONE_PROBE_BIN, domain, layout.participantCount(), 6, temp / "cyclone_probe.log");
  const double flying_to = simTime(run);
  ASSERT_TRUE(probe.exit) << "flip_cyclone_probe did not end";
  EXPECT_EQ(probe.exit->code, 0) << probe.exit->describe() << "\n" << probe.output;
  const json seen = json::parse(probe.json_line, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(seen.is_object()) << "no JSON line from flip_cyclone_probe:\n" << probe.output;
  EXPECT_EQ(seen.value("samples", -1), 0) << probe.json_line;
  EXPECT_EQ(seen.value("matched_writers", -1), 0) << probe.json_line;
  // It was there: every agent, the world and the recorder announced themselves to it.
  EXPECT_GE(seen.value("participants", -1), kProbedAgents + 2) << probe.json_line;
  // And the swarm flew the whole time it listened (the sim clock ran at about real time).
  EXPECT_GT(flying_to - flying_from, 4.0) << "sim time " << flying_from << " -> " << flying_to;

  const auto launched = launcher.waitExit(std::chrono::seconds(240));
  ASSERT_TRUE(launched) << "flip run did not finish";
  EXPECT_EQ(launched->code, 0) << launched->describe();
  const json summary = readJson(run / "summary.json");
  ASSERT_TRUE(summary.is_object()) << "summary.json does not parse";
  EXPECT_EQ(summary.value("agents_reached_goal", -1), kProbedAgents);
  EXPECT_EQ(summary.value("collisions_agent", -1), 0);
  EXPECT_EQ(summary.value("processes_crashed", -1), 0);
}

}  // namespace
