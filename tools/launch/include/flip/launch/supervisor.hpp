// The supervisor of one run: starts world, recorder and agents in one process group, waits for
// the world's ready.json, shows progress, enforces the wall timeout, handles SIGINT/SIGTERM/SIGHUP,
// tears everything down (SIGTERM, grace, SIGKILL, reap) and reports how each process ended.
#pragma once

#include "flip/launch/process_group.hpp"
#include "flip/launch/process_schedule.hpp"
#include "flip/launch/run_files.hpp"

#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace flip::launch {

struct SupervisorParams {
  RunPaths paths;  // run directory; paths.scenario() is the copy the children read
  std::string scenario_name;
  int agents = 1;  // number of agent processes (the copied scenario's agents.count)
  int domain = 0;  // DDS domain id, passed as --domain
  std::string endpoint_discovery = "simple";  // the run's resolved protocol, for the start line
  double duration_s = 60.0;        // the scenario's sim duration, for the progress line only
  double timeout_s = 600.0;        // wall seconds from the start until the run is aborted
  double grace_s = 5.0;            // wall seconds between SIGTERM and SIGKILL at teardown
  double progress_period_s = 1.0;  // status line refresh, wall seconds
  bool quiet = false;              // no status line
  bool tty = false;  // status line rewritten in place (\r) rather than printed every 10 s
  // Scheduled kills and starts of agent processes (sim time), and the agents that start late
  // (not with the others). Timed on the recorder's progress.json (SimClockEstimate).
  std::vector<ProcessAction> process_actions;
  std::set<int> late_joiners;
  double real_time_factor = 1.0;  // the scenario's: the sim clock's rate before it is measured
  std::string impair_from = "discovery";  // network.impair_from, copied into summary.json
  // A run across hosts: this launcher is part `part` (0-based) of `parts` and starts agents
  // [first_agent, first_agent + part_agents); the world and the recorder only on part 0. A part
  // without them ends when its agents have left (each leaves after the flight, PartExit).
  int part = 0;
  int parts = 1;
  int first_agent = 0;
  int part_agents = -1;      // -1: all `agents`
  bool stop_on_eof = false;  // end of standard input stops the run like SIGHUP
  // Nice levels added to every agent process (docs/processes.md, "Priorities"): the world keeps
  // its clock and serves the map however busy the swarm keeps the cores.
  int agent_nice = 19;
  std::filesystem::path world_bin;
  std::filesystem::path recorder_bin;
  std::filesystem::path agent_bin;
};

enum class RunOutcome {
  kCompleted,      // the world finished the flight and every process stopped cleanly
  kProcessFailed,  // a process crashed or had to be killed (the run may still have finished)
  kTimedOut,       // the wall timeout expired
  kInterrupted,    // the launcher got SIGINT, SIGTERM or SIGHUP
  kStartFailed,    // a process could not be started
};
const char* toString(RunOutcome outcome);

struct RunReport {
  RunOutcome outcome = RunOutcome::kStartFailed;
  int signal = 0;              // kInterrupted: the signal received
  bool ready = false;          // ready.json appeared
  double ready_after_s = 0.0;  // wall seconds from the start to ready.json
  double wall_s = 0.0;
  bool all_reaped = false;      // no descendant was left after teardown
  int crashed = 0;              // records in kCrashed
  int killed = 0;               // records in kKilled
  int killed_as_scheduled = 0;  // records in kKilledAsScheduled
  int started_in_flight = 0;    // agent processes started by the schedule (restarts, late joins)
  int start_failures = 0;       // scheduled starts that failed (the run fails)
  std::string detail;           // why a start failed
  std::vector<ProcessRecord> processes;
};

// Exit status of flip_launch for a report: 0, 1 (failed), 3 (timeout), 128 + signal.
int exitCode(const RunReport& report);

// The children of a run (or of its part) that start together, in start order: world, recorder
// (part 0 only), agents (all of the part's but the late joiners). Their --index is the DDS
// participant index of flip::protocol::RunLayout: agent i -> i, world -> N, recorder -> N + 1
// (N + 2 onwards belong to tools such as the hostile publisher).
std::vector<ChildSpec> childSpecs(const SupervisorParams& params);
// Agent `agent`'s process; `incarnation` > 1 names a restart ("agent_003.2", its own log) and
// `rejoin` adds --rejoin (its body is flying: it starts from the world's ground truth).
ChildSpec agentSpec(const SupervisorParams& params, int agent, int incarnation, bool rejoin);
// The world's and the recorder's processes; from the second incarnation on "world.2" with
// --resume (it takes up its checkpoint) and "recorder.2" with --resume (it appends to the run's
// files).
ChildSpec worldSpec(const SupervisorParams& params, int incarnation);
ChildSpec recorderSpec(const SupervisorParams& params, int incarnation);

// Runs the whole life cycle. Blocks SIGINT, SIGTERM, SIGHUP and SIGCHLD while it runs (they are
// waited for with sigtimedwait) and restores the mask afterwards. Writes processes.json as
// processes end and sets summary.json's processes_crashed at the end.
RunReport supervise(const SupervisorParams& params, std::ostream& out);

}  // namespace flip::launch
