// Supervisor life cycle: spawn, wait for ready, progress, timeout, signals, staged teardown.
#include "flip/launch/supervisor.hpp"

#include "flip/launch/blocked_signals.hpp"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>

namespace flip::launch {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kPipeProgressPeriodS = 10.0;  // status line period when stdout is not a TTY

class Run {
 public:
  Run(const SupervisorParams& params, std::ostream& out) : p_(params), out_(out) {}

  RunReport execute();

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void event(const std::string& line);
  void status();
  void writeProcesses();
  void countFailures();  // recounts crashed and killed records into report_
  // Reaps and reports ended processes; returns true when the run must end (world or recorder).
  bool handleEnded();
  // Waits until `done()` or `seconds` pass; a stop signal ends the wait early (and is recorded).
  template <typename Done>
  void waitFor(Done done, double seconds);
  void teardown(bool orderly);
  void finish();
  void runProcessActions();  // the scheduled kills and starts that are due
  void act(const ProcessAction& action, double now);
  void actOnService(const ProcessAction& action, double now);  // the world or the recorder
  bool isAgentRecord(std::size_t i) const {
    const std::string& name = group_.records()[i].spec.name;
    return name.rfind("agent_", 0) == 0;
  }
  bool hasServices() const { return p_.part == 0; }
  bool agentsRunning() const {
    for (std::size_t i = 0; i < group_.records().size(); ++i) {
      if (isAgentRecord(i) && group_.running(i)) return true;
    }
    return false;
  }
  bool stdinEnded();  // --stop-on-eof: standard input reached its end (or failed)

  const SupervisorParams& p_;
  std::ostream& out_;
  BlockedSignals signals_;
  ProcessGroup group_;
  RunReport report_;
  RunInfo info_;
  Clock::time_point start_ = Clock::now();
  double last_status_ = -1e9;
  bool status_shown_ = false;
  bool world_finished_ = false;
  SimClockEstimate sim_clock_{p_.real_time_factor};
  std::size_t next_action_ = 0;
  std::map<int, std::size_t> agent_record_;  // agent id -> its newest process record
  std::map<int, int> incarnations_;          // agent id -> processes started for it
  // The newest world's and recorder's process records (none on a part without them).
  std::size_t world_record_ = hasServices() ? 0 : SIZE_MAX;
  std::size_t recorder_record_ = hasServices() ? 1 : SIZE_MAX;
  int world_incarnations_ = 1;
  int services_down_ = 0;  // world and recorder processes killed and not started again yet
  int recorder_incarnations_ = 1;
};

void Run::runProcessActions() {
  if (next_action_ >= p_.process_actions.size() || !report_.ready) return;
  if (auto progress = readJson(p_.paths.progress());
      progress && progress->is_object() && progress->value("started", false)) {
    const auto sim = progress->find("sim_time_s");
    if (sim != progress->end() && sim->is_number()) {
      sim_clock_.observe(elapsed(), sim->get<double>());
    }
  }
  const std::optional<double> now = sim_clock_.at(elapsed());
  if (!now) return;
  const std::size_t due = dueActions(p_.process_actions, next_action_, *now);
  for (std::size_t k = 0; k < due; ++k) act(p_.process_actions[next_action_++], *now);
}

void Run::act(const ProcessAction& action, double now) {
  char line[160];
  if (action.process != ScheduledProcess::kAgent) {
    actOnService(action, now);
    return;
  }
  const std::string agent = agentSpec(p_, action.agent, 1, false).name;
  if (action.kind == ProcessAction::Kind::kKill) {
    const auto found = agent_record_.find(action.agent);
    if (found == agent_record_.end() || !group_.running(found->second)) {
      std::snprintf(line, sizeof(line), "sim %.1f s: the kill of %s at %.1f s found no process",
                    now, agent.c_str(), action.at_s);
      event(line);
      return;
    }
    group_.killScheduled(found->second);
    std::snprintf(line, sizeof(line), "sim %.1f s: killed %s (scheduled at %.1f s)", now,
                  agent.c_str(), action.at_s);
    event(line);
    return;
  }
  const int incarnation = ++incarnations_[action.agent];
  const ChildSpec spec = agentSpec(p_, action.agent, incarnation, action.rejoin);
  Result<std::size_t> spawned = group_.spawn(spec);
  if (!spawned) {
    ++report_.start_failures;
    std::snprintf(line, sizeof(line), "sim %.1f s: could not start %s: ", now, spec.name.c_str());
    event(line + spawned.error().message);
    return;
  }
  agent_record_[action.agent] = *spawned;
  ++report_.started_in_flight;
  std::snprintf(line, sizeof(line), "sim %.1f s: started %s (%s at %.1f s); log: %s", now,
                spec.name.c_str(), action.rejoin ? "restart" : "late join", action.at_s,
                spec.log.c_str());
  event(line);
  writeProcesses();
}

void Run::actOnService(const ProcessAction& action, double now) {
  const bool world = action.process == ScheduledProcess::kWorld;
  const char* who = world ? "the world" : "the recorder";
  std::size_t& record = world ? world_record_ : recorder_record_;
  char line[200];
  if (action.kind == ProcessAction::Kind::kKill) {
    if (!group_.running(record)) {
      std::snprintf(line, sizeof(line), "sim %.1f s: the kill of %s at %.1f s found no process",
                    now, who, action.at_s);
      event(line);
      return;
    }
    group_.killScheduled(record);
    // No progress.json updates (no recorder, or no clock for it) until it is back.
    ++services_down_;
    sim_clock_.setUnobserved(true, elapsed());
    std::snprintf(line, sizeof(line), "sim %.1f s: killed %s (scheduled at %.1f s)", now, who,
                  action.at_s);
    event(line);
    return;
  }
  const ChildSpec spec =
      world ? worldSpec(p_, ++world_incarnations_) : recorderSpec(p_, ++recorder_incarnations_);
  Result<std::size_t> spawned = group_.spawn(spec);
  if (--services_down_ == 0) sim_clock_.setUnobserved(false, elapsed());
  if (!spawned) {
    ++report_.start_failures;
    report_.detail = std::string(who) + " could not be started again";
    std::snprintf(line, sizeof(line), "sim %.1f s: could not start %s: ", now, spec.name.c_str());
    event(line + spawned.error().message);
    return;
  }
  record = *spawned;
  ++report_.started_in_flight;
  std::snprintf(line, sizeof(line), "sim %.1f s: started %s (restart at %.1f s, %s); log: %s", now,
                spec.name.c_str(), action.at_s,
                world ? "from its checkpoint" : "appending to the run's files", spec.log.c_str());
  event(line);
  writeProcesses();
}

void Run::event(const std::string& line) {
  if (p_.tty && status_shown_) out_ << "\r\033[K";
  out_ << line << "\n" << std::flush;
  status_shown_ = false;
}

void Run::status() {
  if (p_.quiet) return;
  const double period = p_.tty ? p_.progress_period_s : kPipeProgressPeriodS;
  if (elapsed() - last_status_ < period) return;
  last_status_ = elapsed();
  const std::string line = statusLine(report_.ready, readJson(p_.paths.progress()), elapsed(),
                                      p_.duration_s, report_.crashed + report_.killed);
  if (p_.tty) {
    out_ << "\r\033[K" << line << std::flush;
    status_shown_ = true;
  } else {
    out_ << line << "\n" << std::flush;
  }
}

void Run::writeProcesses() {
  info_.outcome = toString(report_.outcome);
  info_.interrupted_by = report_.signal;
  const auto written = writeFileAtomically(p_.paths.processes(),
                                           processesJson(info_, group_.records()).dump(2) + "\n");
  if (!written) event(written.error().message);
}

bool Run::handleEnded() {
  bool end = false;
  const std::vector<std::size_t> ended = group_.reap();
  countFailures();
  for (std::size_t i : ended) {
    const ProcessRecord& r = group_.records()[i];
    if (isFailure(r.state)) {
      event(describeEnd(r) + "; log: " + r.spec.log.string());
    } else if (r.state == ProcessState::kKilledAsScheduled) {
      // act() reported it
    } else if (!r.sent_term && i != world_record_ && hasServices()) {
      event(describeEnd(r) + " before the end of the run");
    }
    if (i == world_record_ && !r.sent_term && r.state != ProcessState::kKilledAsScheduled) {
      world_finished_ = r.state == ProcessState::kExited;
      if (world_finished_) {
        char line[96];
        std::snprintf(line, sizeof(line), "the world finished the flight after %.1f s", elapsed());
        event(line);
      }
      end = true;
    }
    if (i == recorder_record_ && !r.sent_term && !world_finished_ &&
        r.state != ProcessState::kKilledAsScheduled) {
      report_.detail = "the recorder ended before the flight did";
      end = true;
    }
  }
  writeProcesses();
  return end;
}

template <typename Done>
void Run::waitFor(Done done, double seconds) {
  const double until = elapsed() + seconds;
  while (!done() && elapsed() < until) {
    const int sig = signals_.wait(0.05);
    if (isStopSignal(sig)) {
      if (report_.signal == 0) report_.signal = sig;
      event("flip_launch: got SIG" + std::string(sigabbrev_np(sig)) + " during teardown: killing");
      return;
    }
    handleEnded();
  }
}

void Run::teardown(bool orderly) {
  const auto agentsDone = [this] { return !agentsRunning(); };
  if (orderly && report_.signal == 0) {
    // Agents first, then the recorder, so the recorder's summary sees the whole flight.
    for (std::size_t i = 0; i < group_.records().size(); ++i) {
      if (isAgentRecord(i)) group_.terminate(i);
    }
    waitFor(agentsDone, p_.grace_s);
    if (report_.signal == 0 && hasServices() && group_.records().size() > 1) {
      group_.terminate(recorder_record_);
      waitFor([this] { return !group_.running(recorder_record_); }, p_.grace_s);
    }
  }
  if (report_.signal == 0 || !orderly) {
    group_.terminateAll();
    waitFor([this] { return !group_.anyRunning(); }, orderly ? 0.5 : p_.grace_s);
  }
  report_.all_reaped = group_.killAll(5.0);
  handleEnded();
  if (!report_.all_reaped) event("flip_launch: some descendants could not be reaped within 5 s");
}

void Run::countFailures() {
  report_.crashed = 0;
  report_.killed = 0;
  report_.killed_as_scheduled = 0;
  for (const auto& r : group_.records()) {
    report_.crashed += r.state == ProcessState::kCrashed ? 1 : 0;
    report_.killed += r.state == ProcessState::kKilled ? 1 : 0;
    report_.killed_as_scheduled += r.state == ProcessState::kKilledAsScheduled ? 1 : 0;
  }
}

void Run::finish() {
  if (p_.tty && status_shown_) out_ << "\r\033[K" << std::flush;
  countFailures();
  report_.wall_s = elapsed();
  report_.processes = group_.records();
  if (report_.outcome == RunOutcome::kCompleted &&
      (report_.crashed + report_.killed + report_.start_failures) > 0) {
    report_.outcome = RunOutcome::kProcessFailed;
  }
  if (report_.signal != 0 && report_.outcome != RunOutcome::kStartFailed) {
    report_.outcome = RunOutcome::kInterrupted;
  }
  writeProcesses();
  if (auto summary = readJson(p_.paths.summary()); summary && summary->is_object()) {
    (*summary)["processes_crashed"] = report_.crashed + report_.killed;
    (*summary)["processes_killed_as_scheduled"] = report_.killed_as_scheduled;
    (*summary)["processes_started_in_flight"] = report_.started_in_flight;
    (*summary)["process_start_failures"] = report_.start_failures;
    // What a sweep compares besides the flight: the start-up, the whole run, how the network was
    // impaired during it.
    (*summary)["impair_from"] = p_.impair_from;
    (*summary)["discovery_wall_s"] = report_.ready_after_s;
    (*summary)["launch_wall_s"] = report_.wall_s;
    if (auto s = writeFileAtomically(p_.paths.summary(), summary->dump(2) + "\n"); !s) {
      event(s.error().message);
    }
  }
}

bool Run::stdinEnded() {
  pollfd in{STDIN_FILENO, POLLIN, 0};
  if (poll(&in, 1, 0) <= 0) return false;
  if ((in.revents & (POLLIN | POLLHUP)) == 0) return (in.revents & (POLLERR | POLLNVAL)) != 0;
  char buffer[256];
  const ssize_t n = read(STDIN_FILENO, buffer, sizeof buffer);  // input itself is ignored
  return n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR);
}

RunReport Run::execute() {
  info_ = RunInfo{p_.scenario_name, p_.domain, -1, getpid()};
  report_.outcome = RunOutcome::kCompleted;
  if (const Status opened = group_.open(); !opened) {
    report_.outcome = RunOutcome::kStartFailed;
    report_.detail = opened.error().message;
    finish();
    return report_;
  }
  info_.pgid = group_.pgid();
  if (const Status spawned = group_.spawnAll(childSpecs(p_)); !spawned) {
    report_.outcome = RunOutcome::kStartFailed;
    report_.detail = spawned.error().message;
    event(report_.detail);
    teardown(false);
    finish();
    return report_;
  }
  for (std::size_t i = 0; i < group_.records().size(); ++i) {
    // Agents start in id order, late joiners left out (childSpecs).
    if (!isAgentRecord(i)) continue;
    const std::string& name = group_.records()[i].spec.name;
    agent_record_[std::stoi(name.substr(name.find('_') + 1))] = i;
    incarnations_[std::stoi(name.substr(name.find('_') + 1))] = 1;
  }
  writeProcesses();
  char took[32];
  std::snprintf(took, sizeof(took), " in %.2f s", elapsed());
  event("started " + std::to_string(group_.records().size()) + " processes" + took + " in group " +
        std::to_string(group_.pgid()) + " on DDS domain " + std::to_string(p_.domain) + " (" +
        p_.endpoint_discovery + " endpoint discovery); logs in " + p_.paths.logs().string());

  bool orderly = false;
  for (;;) {
    const int sig = signals_.wait(0.1);
    if (isStopSignal(sig)) {
      report_.signal = sig;
      event("flip_launch: got SIG" + std::string(sigabbrev_np(sig)) + ": stopping the run");
      break;
    }
    if (p_.stop_on_eof && stdinEnded()) {
      report_.signal = SIGHUP;
      event("flip_launch: standard input ended: stopping the run");
      break;
    }
    if (!report_.ready && std::filesystem::exists(p_.paths.ready())) {
      report_.ready = true;
      report_.ready_after_s = elapsed();
      char line[96];
      std::snprintf(line, sizeof(line), "ready after %.1f s: flying", report_.ready_after_s);
      event(line);
    }
    if (handleEnded()) {
      orderly = world_finished_;
      if (!world_finished_) report_.outcome = RunOutcome::kProcessFailed;
      break;
    }
    if (!hasServices()) {
      // Another host's part: its agents leave by themselves once the flight is over.
      if (!agentsRunning()) {
        orderly = true;
        if (report_.crashed + report_.killed > 0) report_.outcome = RunOutcome::kProcessFailed;
        event("every agent of part " + std::to_string(p_.part + 1) + "/" +
              std::to_string(p_.parts) + " has left");
        break;
      }
      if (report_.crashed > 0) {
        report_.outcome = RunOutcome::kProcessFailed;
        break;
      }
    }
    if (elapsed() >= p_.timeout_s) {
      report_.outcome = RunOutcome::kTimedOut;
      char line[96];
      std::snprintf(line, sizeof(line), "flip_launch: wall timeout of %.0f s reached: stopping",
                    p_.timeout_s);
      event(line);
      break;
    }
    runProcessActions();
    status();
  }
  teardown(orderly);
  finish();
  return report_;
}

}  // namespace

const char* toString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kProcessFailed:
      return "process_failed";
    case RunOutcome::kTimedOut:
      return "timed_out";
    case RunOutcome::kInterrupted:
      return "interrupted";
    case RunOutcome::kStartFailed:
      return "start_failed";
  }
  return "unknown";
}

int exitCode(const RunReport& report) {
  switch (report.outcome) {
    case RunOutcome::kCompleted:
      return 0;
    case RunOutcome::kTimedOut:
      return 3;
    case RunOutcome::kInterrupted:
      return 128 + report.signal;
    case RunOutcome::kProcessFailed:
    case RunOutcome::kStartFailed:
      break;
  }
  return 1;
}

namespace {

// The arguments every child gets (docs/processes.md, section 2).
std::vector<std::string> commonArgs(const SupervisorParams& p, int index) {
  return {"--scenario", p.paths.scenario().string(), "--domain",  std::to_string(p.domain),
          "--index",    std::to_string(index),       "--run-dir", p.paths.dir.string()};
}

}  // namespace

std::vector<ChildSpec> childSpecs(const SupervisorParams& p) {
  // Spawn order world, recorder, agents; DDS indices follow protocol::RunLayout (agents first).
  std::vector<ChildSpec> specs;
  if (p.part == 0) {
    specs.push_back(worldSpec(p, 1));
    specs.push_back(recorderSpec(p, 1));
  }
  const int end = p.part_agents < 0 ? p.agents : p.first_agent + p.part_agents;
  for (int i = p.first_agent; i < end; ++i) {
    if (p.late_joiners.count(i) == 0) specs.push_back(agentSpec(p, i, 1, false));
  }
  return specs;
}

ChildSpec agentSpec(const SupervisorParams& p, int agent, int incarnation, bool rejoin) {
  char name[48];
  if (incarnation > 1) {
    std::snprintf(name, sizeof(name), "agent_%03d.%d", agent, incarnation);
  } else {
    std::snprintf(name, sizeof(name), "agent_%03d", agent);
  }
  std::vector<std::string> args = commonArgs(p, agent);
  args.insert(args.end(), {"--agent-id", std::to_string(agent)});
  if (rejoin) args.emplace_back("--rejoin");
  ChildSpec spec{name, p.agent_bin, args, p.paths.log(name)};
  spec.nice_increment = p.agent_nice;
  return spec;
}

ChildSpec worldSpec(const SupervisorParams& p, int incarnation) {
  std::string name = "world";
  std::vector<std::string> args = commonArgs(p, p.agents);
  if (incarnation > 1) {
    name += "." + std::to_string(incarnation);
    args.emplace_back("--resume");
  }
  return {name, p.world_bin, args, p.paths.log(name)};
}

ChildSpec recorderSpec(const SupervisorParams& p, int incarnation) {
  std::string name = "recorder";
  std::vector<std::string> args = commonArgs(p, p.agents + 1);
  if (incarnation > 1) {
    name += "." + std::to_string(incarnation);
    args.emplace_back("--resume");
  }
  return {name, p.recorder_bin, args, p.paths.log(name)};
}

RunReport supervise(const SupervisorParams& params, std::ostream& out) {
  Run run(params, out);
  return run.execute();
}

}  // namespace flip::launch
