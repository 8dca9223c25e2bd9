// The world process's loop: discovery until every agent and the recorder are ready, then paced
// ticks (lockstep holds at replanning instants), then the stop sequence. Logs to stdout.
#include "world_node.hpp"

#include "flip/scenario_network/network_emulation.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdarg>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <utility>

namespace flip::sim_world {
namespace {

constexpr double kIdlePeriodS = 0.2;     // wall s between clock samples before the start
constexpr double kStatusPeriodS = 10.0;  // wall s between status lines
constexpr double kStopLingerS = 0.5;     // wall s between the stop command and the exit
constexpr double kHoldPollS = 0.002;     // wall s between trajectory polls while holding

double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double processCpu() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void line(const char* format, ...) __attribute__((format(printf, 1, 2)));
void line(const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::fputs("flip_world: ", stdout);
  std::vfprintf(stdout, format, args);
  std::fputc('\n', stdout);
  std::fflush(stdout);
  va_end(args);
}

}  // namespace

Result<std::unique_ptr<WorldNode>> WorldNode::create(const WorldOptions& options,
                                                     const scenario::Scenario& scenario,
                                                     WorldMap map, int signal_fd) {
  const auto n = static_cast<uint32_t>(scenario.agents.count);
  const transport::RunLayout layout{n};
  if (options.index != layout.worldIndex()) {
    return Error{"--index: the world is participant " + std::to_string(layout.worldIndex()) +
                 " (agents.count), got " + std::to_string(options.index)};
  }
  Result<WorldSetup> setup = setupFromScenario(scenario, map.tree);
  if (!setup) {
    return setup.error();
  }
  Result<transport::NetworkEmulation> emulation = scenario_network::networkEmulationFor(scenario);
  if (!emulation) {
    return emulation.error();
  }
  Result<planning::PlannerParams> planner = plannerParamsFor(scenario);
  if (!planner) {
    return planner.error();
  }
  std::unique_ptr<WorldNode> node(new WorldNode());
  node->options_ = options;
  node->scenario_ = scenario;
  node->map_ = std::move(map);
  node->signal_fd_ = signal_fd;
  node->sim_ = std::make_unique<WorldSim>(std::move(*setup));
  node->gate_ = std::make_unique<LockstepGate>(LockstepParams{planner->replan_period_s, 5.0});
  const auto& clock = scenario.world.clock;
  PacerParams pacing;
  pacing.period_s = 1.0 / (clock.tick_hz * clock.real_time_factor);
  node->pacer_ = std::make_unique<TickPacer>(pacing);

  transport::ParticipantConfig config;
  config.domain_id = options.domain;
  config.participant_index = options.index;
  config.participant_count = layout.participantCount();
  config.agent_count = n;
  config.name = "flip_world";
  config.emulation = *emulation;
  config.log = [](std::string_view text) {
    line("transport: %.*s", static_cast<int>(text.size()), text.data());
  };
  Result<std::unique_ptr<transport::Participant>> participant = transport::Participant::create(config);
  if (!participant) {
    return participant.error();
  }
  node->participant_ = std::move(*participant);
  transport::Participant& p = *node->participant_;
  auto clock_w = p.createWriter<transport::ClockTick>();
  auto truth_w = p.createWriter<transport::GroundTruth>();
  auto map_w = p.createWriter<transport::ObstacleMap>();
  auto events_w = p.createWriter<transport::Event>();
  auto commands_w = p.createWriter<transport::Command>();
  auto traj_r = p.createReader<transport::AgentTrajectory>();
  for (const Error* e : {clock_w ? nullptr : &clock_w.error(), truth_w ? nullptr : &truth_w.error(),
                         map_w ? nullptr : &map_w.error(), events_w ? nullptr : &events_w.error(),
                         commands_w ? nullptr : &commands_w.error(),
                         traj_r ? nullptr : &traj_r.error()}) {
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
  taken_.clear();
  trajectories_->take(taken_);
  for (const transport::AgentTrajectory& t : taken_) {
    const TrackUpdate u = sim_->onTrajectory(t);
    if (u != TrackUpdate::kAccepted && event_lines_.allow(wall())) {
      line("trajectory of agent %u seq %u dropped: %s", t.agent_id, t.seq, toString(u));
    }
  }
}

void WorldNode::logEvent(const transport::Event& e) {
  if (!event_lines_.allow(wall())) {
    return;
  }
  char other[24] = "";
  if (e.kind == transport::EventKind::kCollisionAgent) {
    std::snprintf(other, sizeof(other), "-%u", e.other_id);
  }
  char until[40] = "";
  if (e.end_time > e.sim_time) {
    std::snprintf(until, sizeof(until), " until %.2f s", e.end_time);
  }
  line("event %.2f s %s agent %u%s %s%s value %.3f at (%.2f, %.2f, %.2f)", e.sim_time,
       toString(e.kind), e.agent_id, other, e.detail.c_str(), until, e.value, e.position.x(),
       e.position.y(), e.position.z());
}

void WorldNode::publishEvents(std::vector<transport::Event>& events) {
  for (transport::Event& e : events) {
    e.seq = ++event_seq_;
    if (!events_->publish(e)) {
      ++publish_failures_;
    }
    logEvent(e);
  }
  events.clear();
}

void WorldNode::publishCommand(transport::Command command) {
  command.seq = ++command_seq_;
  if (!commands_->publish(command)) {
    ++publish_failures_;
  }
  const bool one = command.target != transport::kNoAgent;
  line("command %.2f s %s to %s%s%s", command.sim_time, toString(command.kind),
       one ? "agent " : "every agent", one ? std::to_string(command.target).c_str() : "",
       command.kind == transport::CommandKind::kFault
           ? (std::string(" (") + toString(command.fault_type) + ")").c_str()
           : "");
}

void WorldNode::publishClock(bool running) {
  transport::ClockTick c;
  c.sim_time = sim_->now();
  c.tick = clock_tick_++;
  c.step = sim_->step();
  c.rate = scenario_.world.clock.real_time_factor;
  c.running = running;
  c.lockstep = scenario_.world.clock.lockstep;
  if (!clock_->publish(c)) {
    ++publish_failures_;
  }
}

bool WorldNode::writeReady(double discovery_s) {
  namespace fs = std::filesystem;
  const fs::path dir(options_.run_dir);
  const fs::path tmp = dir / ".ready.json.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    char text[160];
    std::snprintf(text, sizeof(text), "{\"agents_matched\": %d, \"discovery_s\": %.3f}\n",
                  scenario_.agents.count, discovery_s);
    out << text;
    if (!out.flush()) {
      line("cannot write %s", tmp.c_str());
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, dir / "ready.json", ec);
  if (ec) {
    line("cannot rename %s to ready.json: %s", tmp.c_str(), ec.message().c_str());
    return false;
  }
  return true;
}

void WorldNode::logStatus(bool flying) {
  const double now = wall();
  if (now < next_status_) {
    return;
  }
  next_status_ = now + kStatusPeriodS;
  const double cpu = processCpu();
  const double cpu_share = (cpu - process_cpu0_) / kStatusPeriodS;
  process_cpu0_ = cpu;
  const transport::NetworkCounters net = participant_->networkCounters();
  const uint64_t rejected = participant_->rejections().rejected();
  const uint64_t dropped = sim_->tracks().counters().dropped();
  if (!flying) {
    const ReadyCheck r = sim_->ready(false);
    line("discovering %.0f s: %s, participants %u, ground-truth readers %u", now - wall0_,
         r.summary().c_str(), participant_->discoveredParticipants(),
         ground_truth_->matchedReaders());
    return;
  }
  const CollisionCounts& c = sim_->collisions().counts();
  const double tick_ms = tick_count_ > 0 ? 1e3 * tick_cpu_s_ / static_cast<double>(tick_count_) : 0.0;
  line("status sim %.2f s  rtf %.2f (target %.2f, overall %.2f)  agents up %u/%d  collisions %llu "
       "(obstacle %llu, agent %llu, open %zu)  tick cpu %.3f ms  process cpu %.1f%%  dropped: "
       "network %llu, rejected %llu, world %llu  late ticks %llu  lockstep %llu/%llu timed out  "
       "log lines suppressed %llu",
       sim_->now(), rate_.window(now, sim_->now()), scenario_.world.clock.real_time_factor,
       rate_.overall(now, sim_->now()), sim_->tracks().upCount(), scenario_.agents.count,
       static_cast<unsigned long long>(c.obstacle + c.agent),
       static_cast<unsigned long long>(c.obstacle), static_cast<unsigned long long>(c.agent),
       sim_->collisions().open(), tick_ms, 100.0 * cpu_share,
       static_cast<unsigned long long>(net.total.dropped()),
       static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(dropped),
       static_cast<unsigned long long>(pacer_->lateTicks()),
       static_cast<unsigned long long>(gate_->timeouts()),
       static_cast<unsigned long long>(gate_->instants()),
       static_cast<unsigned long long>(event_lines_.suppressed()));
  tick_cpu_s_ = 0.0;
  tick_count_ = 0;
}

bool WorldNode::discover() {
  const uint32_t recorder = transport::RunLayout{static_cast<uint32_t>(scenario_.agents.count)}
                                .recorderIndex();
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

bool WorldNode::fly() {
  sim_->start();
  rate_.start(wall(), 0.0);
  while (true) {
    takeTrajectories();
    const double cpu0 = threadCpu();
    const TickOutput& out = sim_->tick();
    tick_cpu_s_ += threadCpu() - cpu0;
    ++tick_count_;
    publishClock(true);
    if (!ground_truth_->publish(out.ground_truth)) {
      ++publish_failures_;
    }
    for (const transport::Command& c : out.commands) {
      publishCommand(c);
    }
    pending_events_ = out.events;
    publishEvents(pending_events_);
    if (out.finish != FinishReason::kNotYet) {
      finishRun(toString(out.finish));
      return true;
    }
    logStatus(true);
    holdLockstep();
    if (!waitUntil(pacer_->next(wall()))) {
      return false;
    }
  }
}

void WorldNode::finishRun(const char* reason) {
  sim_->finish(pending_events_);
  publishEvents(pending_events_);
  transport::Command stop;
  stop.kind = transport::CommandKind::kStop;
  stop.sim_time = sim_->now();
  publishCommand(stop);
  publishClock(false);
  const double now = wall();
  const CollisionCounts& c = sim_->collisions().counts();
  line("flight over (%s) at sim %.2f s after %.1f wall s: achieved rtf %.3f, collisions obstacle "
       "%llu agent %llu, late ticks %llu, lockstep timeouts %llu, trajectories dropped %llu, "
       "samples rejected %llu, datagrams dropped %llu, publish failures %llu",
       reason, sim_->now(), now - start_wall_, rate_.overall(now, sim_->now()),
       static_cast<unsigned long long>(c.obstacle), static_cast<unsigned long long>(c.agent),
       static_cast<unsigned long long>(pacer_->lateTicks()),
       static_cast<unsigned long long>(gate_->timeouts()),
       static_cast<unsigned long long>(sim_->tracks().counters().dropped()),
       static_cast<unsigned long long>(participant_->rejections().rejected()),
       static_cast<unsigned long long>(participant_->networkCounters().total.dropped()),
       static_cast<unsigned long long>(publish_failures_));
}

int WorldNode::run() {
  wall0_ = wall();
  next_status_ = wall0_ + kStatusPeriodS;
  process_cpu0_ = processCpu();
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
  if (!discover()) {
    return 0;
  }
  const double discovery_s = wall() - wall0_;
  if (!writeReady(discovery_s)) {
    return 1;
  }
  line("ready after %.2f s: every agent and the recorder matched; starting the clock", discovery_s);
  transport::Command start;
  start.kind = transport::CommandKind::kStart;
  publishCommand(start);
  start_wall_ = wall();
  next_status_ = start_wall_ + kStatusPeriodS;
  if (!fly()) {
    publishClock(false);
    return 0;
  }
  waitUntil(wall() + kStopLingerS);
  return 0;
}

}  // namespace flip::sim_world
