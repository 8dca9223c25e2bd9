// The world process's loop: discovery until every agent and the recorder are ready, then paced
// ticks (lockstep holds at replanning instants), then the stop sequence. Logs to stdout.
#include "flip/sim_world/world_node.hpp"

#include "log_line.hpp"

#include "flip/participant_setup/participant_setup.hpp"
#include "flip/scenario/planner_params.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string_view>
#include <utility>

namespace flip::sim_world {
namespace {

constexpr double kIdlePeriodS = 0.2;  // wall s between clock samples before the start
constexpr double kStopLingerS = 0.5;  // wall s between the stop command and the exit
constexpr double kHoldPollS = 0.002;  // wall s between trajectory polls while holding

double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

Result<std::unique_ptr<WorldNode>> WorldNode::create(const WorldOptions& options,
                                                     const scenario::Scenario& scenario,
                                                     WorldMap map, int signal_fd,
                                                     const transport::TransportOverrides& dds) {
  const auto n = static_cast<uint32_t>(scenario.agents.count);
  const protocol::RunLayout layout{n};
  if (options.index != layout.worldIndex()) {
    return Error{"--index: the world is participant " + std::to_string(layout.worldIndex()) +
                 " (agents.count), got " + std::to_string(options.index)};
  }
  Result<WorldSetup> setup = setupFromScenario(scenario, map.tree);
  if (!setup) {
    return setup.error();
  }
  Result<transport::ParticipantConfig> config = participant_setup::participantConfigFor(
      scenario, participant_setup::Role::kWorld, 0, options.domain, options.run_dir);
  if (!config) {
    return config.error();
  }
  Result<planning::PlannerParams> planner = scenario::plannerParamsFor(scenario);
  if (!planner) {
    return planner.error();
  }
  std::unique_ptr<WorldNode> node(new WorldNode());
  node->options_ = options;
  node->scenario_ = scenario;
  node->map_ = std::move(map);
  node->signal_fd_ = signal_fd;
  node->sim_ = std::make_unique<WorldSim>(std::move(*setup));
  for (const scenario::ServiceFaultSpec& f : scenario.service_faults) {
    node->checkpoints_ = node->checkpoints_ || f.process == scenario::ServiceProcess::kWorld;
  }
  node->gate_ = std::make_unique<LockstepGate>(LockstepParams{planner->replan_period_s, 5.0});
  const auto& clock = scenario.world.clock;
  PacerParams pacing;
  pacing.period_s = 1.0 / (clock.tick_hz * clock.real_time_factor);
  node->pacer_ = std::make_unique<TickPacer>(pacing);
  if (clock.adaptive && !clock.lockstep) {  // in lockstep the world waits for the plans anyway
    node->governor_ = std::make_unique<ClockGovernor>(ClockGovernorParams{
        .asked_rate = clock.real_time_factor, .lead_s = planner->replan_lead_s});
  }

  dds.applyTo(*config);
  config->log = [](std::string_view text) {
    line("transport: %.*s", static_cast<int>(text.size()), text.data());
  };
  Result<std::unique_ptr<transport::Participant>> participant =
      transport::Participant::create(*config);
  if (!participant) {
    return participant.error();
  }
  node->participant_ = std::move(*participant);
  transport::Participant& p = *node->participant_;
  auto clock_w = p.createWriter<protocol::ClockTick>();
  auto truth_w = p.createWriter<protocol::GroundTruth>();
  auto map_w = p.createWriter<protocol::ObstacleMap>();
  auto events_w = p.createWriter<protocol::Event>();
  auto commands_w = p.createWriter<protocol::Command>();
  auto traj_r = p.createReader<protocol::AgentTrajectory>();
  for (const Error* e :
       {clock_w ? nullptr : &clock_w.error(), truth_w ? nullptr : &truth_w.error(),
        map_w ? nullptr : &map_w.error(), events_w ? nullptr : &events_w.error(),
        commands_w ? nullptr : &commands_w.error(), traj_r ? nullptr : &traj_r.error()}) {
    if (e != nullptr) {
      return *e;
    }
  }
  node->clock_ = std::move(*clock_w);
  node->ground_truth_ = std::move(*truth_w);
  node->map_writer_ = std::move(*map_w);
  node->events_ = std::move(*events_w);
  node->commands_ = std::move(*commands_w);
  node->trajectories_ = std::move(*traj_r);
  return node;
}

WorldNode::~WorldNode() {
  if (participant_) {
    participant_->wake();
  }
}

double WorldNode::wall() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool WorldNode::waitUntil(double wall_deadline) {
  while (signal_ == 0) {
    const double left = wall_deadline - wall();
    timespec ts{};
    if (left > 0.0) {
      ts.tv_sec = static_cast<time_t>(left);
      ts.tv_nsec = static_cast<long>((left - static_cast<double>(ts.tv_sec)) * 1e9);
    }
    pollfd fd{signal_fd_, POLLIN, 0};
    const int ready = ppoll(&fd, 1, &ts, nullptr);
    if (ready > 0) {
      signalfd_siginfo info{};
      if (read(signal_fd_, &info, sizeof(info)) == static_cast<ssize_t>(sizeof(info))) {
        signal_ = static_cast<int>(info.ssi_signo);
        line("signal %d (%s): stopping", signal_, strsignal(signal_));
      }
    }
    if (left <= 0.0 || ready == 0) {
      break;
    }
  }
  return signal_ == 0;
}

void WorldNode::takeTrajectories() {
  trajectories_->setSimTime(sim_->now());
  participant_->setSimTime(sim_->now());  // windowed link rules of the emulated network
  taken_.clear();
  taken_from_.clear();
  trajectories_->take(taken_, &taken_from_);
  for (size_t i = 0; i < taken_.size(); ++i) {
    const protocol::AgentTrajectory& t = taken_[i];
    const TrackUpdate u = sim_->onTrajectory(t, taken_from_[i].sender.incarnation);
    if (governor_ && u == TrackUpdate::kAccepted) governor_->onPlan(t.planner.plan_time_ms * 1e-3);
    if (u != TrackUpdate::kAccepted && event_lines_.allow(wall())) {
      line("trajectory of agent %u seq %u dropped: %s", t.agent_id, t.seq, toString(u));
    }
  }
}

void WorldNode::publishEvents(std::vector<protocol::Event>& events) {
  for (protocol::Event& e : events) {
    e.seq = ++event_seq_;
    if (!events_->publish(e)) {
      ++publish_failures_;
    }
    logEvent(e);
  }
  events.clear();
}

void WorldNode::publishCommand(protocol::Command command) {
  command.seq = ++command_seq_;
  if (!commands_->publish(command)) {
    ++publish_failures_;
  }
  const bool one = command.target != protocol::kNoAgent;
  line("command %.2f s %s to %s%s%s", command.sim_time, toString(command.kind),
       one ? "agent " : "every agent", one ? std::to_string(command.target).c_str() : "",
       command.kind == protocol::CommandKind::kFault
           ? (std::string(" (") + protocol::toString(command.fault.kind) + ")").c_str()
           : "");
}

void WorldNode::publishClock(bool running) {
  protocol::ClockTick c;
  c.sim_time = sim_->now();
  c.tick = clock_tick_++;
  c.step = sim_->step();
  c.rate = clockRate();
  c.running = running;
  c.lockstep = scenario_.world.clock.lockstep;
  if (running) participant_->clockStarted();  // network.impair_from: clock_start
  if (!clock_->publish(c)) {
    ++publish_failures_;
  }
}

double WorldNode::clockRate() const {
  return governor_ ? governor_->rate() : scenario_.world.clock.real_time_factor;
}

void WorldNode::governClock() {
  const double before = clockRate();
  if (!governor_ || !governor_->update(wall())) return;
  pacer_->setPeriod(1.0 / (scenario_.world.clock.tick_hz * governor_->rate()));
  if (event_lines_.allow(wall())) {
    line("clock rate %.3f (asked %.3f): the agents' plans %s", governor_->rate(),
         scenario_.world.clock.real_time_factor,
         governor_->rate() < before ? "come late, slower" : "keep up, faster");
  }
}

bool WorldNode::discover() {
  const uint32_t recorder =
      protocol::RunLayout{static_cast<uint32_t>(scenario_.agents.count)}.recorderIndex();
  while (true) {
    takeTrajectories();
    sim_->idle(pending_events_);
    publishEvents(pending_events_);
    publishClock(false);
    bool recorder_seen = false;
    for (uint32_t index : participant_->discoveredIndices()) {
      recorder_seen = recorder_seen || index == recorder;
    }
    const ReadyCheck ready = sim_->ready(recorder_seen && ground_truth_->matchedReaders() >= 1);
    if (ready.ready) {
      return true;
    }
    logStatus(false);
    if (!waitUntil(wall() + kIdlePeriodS)) {
      return false;
    }
  }
}

void WorldNode::holdLockstep() {
  const double instant = gate_->instantAt(sim_->now(), sim_->step());
  if (!scenario_.world.clock.lockstep || std::isnan(instant)) {
    return;
  }
  gate_->arm(instant, wall());
  while (true) {
    takeTrajectories();
    const GateState state = gate_->poll(sim_->gateAgents(), wall());
    if (state == GateState::kTimedOut) {
      line("lockstep: %u agent(s) did not replan for t = %.2f s within 5 s; going on",
           gate_->waitingFor(), instant);
    }
    if (state != GateState::kHolding || !waitUntil(wall() + kHoldPollS)) {
      break;
    }
  }
  pacer_->restart(wall());
}

bool WorldNode::fly(bool resumed) {
  if (!resumed) sim_->start();
  rate_.start(wall(), sim_->now());
  while (true) {
    takeTrajectories();
    const double cpu0 = threadCpu();
    const TickOutput& out = sim_->tick();
    tick_cpu_s_ += threadCpu() - cpu0;
    ++tick_count_;
    // One clock sample every few ticks (world.clock.broadcast_hz), the first tick's included:
    // each is a delivery to every process, and the agents run on between samples.
    if (flight_ticks_++ % static_cast<uint64_t>(scenario_.world.clock.ticksPerClockSample()) == 0) {
      publishClock(true);
    }
    if (!ground_truth_->publish(out.ground_truth)) {
      ++publish_failures_;
    }
    for (const protocol::Command& c : out.commands) {
      publishCommand(c);
    }
    pending_events_ = out.events;
    publishEvents(pending_events_);
    if (out.finish != FinishReason::kNotYet) {
      finishRun(toString(out.finish));
      return true;
    }
    governClock();
    logStatus(true);
    checkpointIfDue();
    holdLockstep();
    if (!waitUntil(pacer_->next(wall()))) {
      return false;
    }
  }
}

int WorldNode::run() {
  wall0_ = wall();
  next_status_ = wall0_ + kStatusPeriodS;
  status_wall_ = wall0_;
  process_cpu0_ = processCpuSeconds();
  line("map %s; %d agents; domain %u, participant %u; tick %.0f Hz, real-time factor %.2f%s",
       map_.summary.c_str(), scenario_.agents.count, options_.domain, options_.index,
       scenario_.world.clock.tick_hz, scenario_.world.clock.real_time_factor,
       scenario_.world.clock.lockstep ? ", lockstep" : "");
  if (map_.incomplete) {
    line("warning: the forest is incomplete (fewer obstacles fit than requested)");
  }
  if (!map_writer_->publish(map_.message)) {
    line("cannot publish the map");
    return 1;
  }
  if (options_.resume) {
    if (!resumeFromCheckpoint()) return signal_ != 0 ? 0 : 1;  // a stop signal while waiting
    start_wall_ = wall();
    next_status_ = start_wall_ + kStatusPeriodS;
    pacer_->restart(wall());
    if (!fly(true)) {
      publishClock(false);
      return 0;
    }
    waitUntil(wall() + kStopLingerS);
    return 0;
  }
  if (!discover()) {
    return 0;
  }
  const double discovery_s = wall() - wall0_;
  if (!writeReady(discovery_s)) {
    return 1;
  }
  line("ready after %.2f s: every agent and the recorder matched; starting the clock", discovery_s);
  protocol::Command start;
  start.kind = protocol::CommandKind::kStart;
  publishCommand(start);
  start_wall_ = wall();
  next_status_ = start_wall_ + kStatusPeriodS;
  if (!fly(false)) {
    publishClock(false);
    return 0;
  }
  waitUntil(wall() + kStopLingerS);
  return 0;
}

}  // namespace flip::sim_world
