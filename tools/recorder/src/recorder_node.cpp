// flip_recorder's participant and wait loop: clock first (the trajectory reader's sim time and
// message ages use it), then map, commands, events, trajectories and ground truth.
#include "flip/recorder/recorder_node.hpp"

#include "flip/participant_setup/participant_setup.hpp"
#include "flip/protocol/host_layout.hpp"
#include "flip/scenario/loader.hpp"

#include <chrono>
#include <cstdio>

namespace flip::recorder {
namespace {

double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <typename T>
Status makeReader(transport::Participant& p, std::unique_ptr<transport::Reader<T>>& out) {
  auto r = p.createReader<T>();
  if (!r) return r.error();
  out = std::move(r).value();
  return Status::success();
}

}  // namespace

Result<std::unique_ptr<RecorderNode>> RecorderNode::create(
    const Options& options, const transport::TransportOverrides& dds) {
  const Result<scenario::Scenario> loaded = scenario::loadScenario(options.scenario);
  if (!loaded) return loaded.error();
  const scenario::Scenario& s = *loaded;
  const int n = s.agents.count;
  const Result<Eigen::Matrix3Xd> desired = scenario::desiredFormation(s.agents.formation, n);
  if (!desired) return desired.error();

  std::unique_ptr<RecorderNode> node(new RecorderNode());
  RecorderParams params;
  params.run_dir = options.run_dir;
  params.rate_hz = s.recorder.rate_hz;
  params.metrics.agent_radius_m = s.agents.radius_m;
  params.write_positions = options.positions;
  params.resume = options.resume;
  if (!s.network.hosts.empty() && !s.network.clocks_synchronized) {
    // Agents off the recorder's host (the first) have clocks of their own.
    const protocol::HostLayout hosts(protocol::RunLayout{static_cast<uint32_t>(n)},
                                     s.network.hosts);
    for (int i = 0; i < n; ++i) {
      params.wall_clock_unknown.push_back(hosts.partOf(static_cast<uint32_t>(i)) != 0);
    }
  }
  auto recorder = Recorder::create(params, s.agents.goal_center, *desired);
  if (!recorder) return recorder.error();
  node->recorder_ = std::move(recorder).value();

  Result<transport::ParticipantConfig> config = participant_setup::participantConfigFor(
      s, participant_setup::Role::kRecorder, 0, options.domain, options.run_dir);
  if (!config) return config.error();
  if (options.index != config->participant_index) {
    return Error{"--index: the recorder is participant " +
                 std::to_string(config->participant_index) + " (agents.count + 1), got " +
                 std::to_string(options.index)};
  }
  dds.applyTo(*config);
  auto participant = transport::Participant::create(*config);
  if (!participant) return participant.error();
  node->participant_ = std::move(participant).value();

  transport::Participant& p = *node->participant_;
  for (const Status& st : {makeReader(p, node->clock_), makeReader(p, node->ground_truth_),
                           makeReader(p, node->trajectories_), makeReader(p, node->events_),
                           makeReader(p, node->commands_), makeReader(p, node->map_)}) {
    if (!st) return st.error();
  }
  std::fprintf(stderr, "flip_recorder: %d agents, domain %u, index %u, emulation %s, %s %s\n", n,
               options.domain, options.index, config->emulation.enabled ? "on" : "off",
               options.resume ? "resuming" : "writing", options.run_dir.c_str());
  if (options.resume) {
    std::fprintf(stderr, "flip_recorder: %s\n", node->recorder_->resumeNote().c_str());
  }
  return node;
}

void RecorderNode::logLimited(const std::string& message, double wall_s) {
  if (message == last_log_ && wall_s - last_log_s_ < 10.0) return;
  last_log_ = message;
  last_log_s_ = wall_s;
  std::fprintf(stderr, "flip_recorder: %s\n", message.c_str());
}

void RecorderNode::drain(double wall_s) {
  std::vector<protocol::ClockTick> ticks;
  clock_->take(ticks);
  for (const protocol::ClockTick& t : ticks) {
    recorder_->onClock(t, wall_s);
    if (t.running) participant_->clockStarted();  // network.impair_from: clock_start
  }
  trajectories_->setSimTime(recorder_->simTime());
  participant_->setSimTime(recorder_->simTime());  // windowed link rules of the emulated network

  std::vector<protocol::ObstacleMap> maps;
  map_->take(maps);
  for (const protocol::ObstacleMap& m : maps) {
    const Status s = recorder_->onMap(m);
    logLimited(s ? "map v" + std::to_string(m.version) + " (" + m.source + ") received"
                 : s.error().message,
               wall_s);
  }
  std::vector<protocol::Command> commands;
  commands_->take(commands);
  for (const protocol::Command& c : commands) recorder_->onCommand(c, wall_s);
  std::vector<protocol::Event> events;
  events_->take(events);
  for (const protocol::Event& e : events) recorder_->onEvent(e);

  std::vector<protocol::AgentTrajectory> trajectories;
  std::vector<protocol::ReceiveInfo> infos;
  trajectories_->take(trajectories, &infos);
  for (size_t i = 0; i < trajectories.size(); ++i) {
    recorder_->onTrajectory(trajectories[i], infos[i]);
  }
  std::vector<protocol::GroundTruth> samples;
  ground_truth_->take(samples);
  for (const protocol::GroundTruth& g : samples) recorder_->onGroundTruth(g, wall_s);
}

Status RecorderNode::run(const std::atomic<bool>& stop) {
  bool announced = false;
  while (!stop.load()) {
    participant_->waitForData(std::chrono::milliseconds(50));
    const double now = wallNow();
    drain(now);
    if (!announced && recorder_->started()) {
      announced = true;
      logLimited("clock started", now);
    }
    recorder_->setOwnNetwork(participant_->networkStats());
    const Status s = recorder_->tick(now);
    if (!s) logLimited(s.error().message, now);
  }
  const double now = wallNow();
  drain(now);
  recorder_->setOwnNetwork(participant_->networkStats());
  Status s = recorder_->finish(now);
  std::fprintf(stderr, "flip_recorder: stopped after %d rows, summary %s\n", recorder_->rows(),
               s ? "written" : s.error().message.c_str());
  return s;
}

}  // namespace flip::recorder
