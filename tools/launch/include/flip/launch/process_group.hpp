// Child processes of one run in ONE process group that the launcher owns: spawning with logs and a
// parent-death signal, signalling one child or the group, reaping, and a final kill that leaves no
// descendant behind (the launcher is a child subreaper, so orphans come back to it).
#pragma once

#include "flip/common/result.hpp"

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace flip::launch {

struct ChildSpec {
  std::string name;               // "world", "recorder", "agent_007": also the log name
  std::filesystem::path binary;   // executable path
  std::vector<std::string> args;  // argv[1..]
  std::filesystem::path log;      // stdout and stderr go here (truncated)
  // Optional redirections (the parts of a run across hosts): standard input from this file or,
  // when >= 0, from this descriptor (the read end of a pipe the launcher keeps the write end
  // of) instead of /dev/null; standard error to its own file instead of `log`.
  std::filesystem::path stdin_file;
  int stdin_fd = -1;
  std::filesystem::path stderr_log;
  // Added to the child's nice value before exec (>= 0: any user may lower its own priority).
  int nice_increment = 0;
};

enum class ProcessState {
  kRunning,
  kExited,             // exit code 0
  kCrashed,            // non-zero exit code, or a signal the launcher did not send
  kStopped,            // died of the SIGTERM the launcher sent (a clean stop)
  kKilled,             // needed the launcher's SIGKILL: did not stop within the grace period
  kKilledAsScheduled,  // the scenario's kill: the launcher's SIGKILL at its time (not a failure)
};
const char* toString(ProcessState state);
// Crashed or killed: the run exits non-zero.
bool isFailure(ProcessState state);

struct ProcessRecord {
  ChildSpec spec;
  pid_t pid = -1;
  ProcessState state = ProcessState::kRunning;
  int exit_code = -1;  // valid when the process exited
  int signal = 0;      // valid when a signal ended it
  bool sent_term = false;
  bool sent_kill = false;
  bool scheduled_kill = false;  // killScheduled() sent its SIGKILL
  double ended_after_s = 0.0;   // wall seconds from ProcessGroup::open() to the reap
};

class ProcessGroup {
 public:
  ProcessGroup() = default;
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  // Safety net: kills and reaps whatever is left.
  ~ProcessGroup();

  // Makes the launcher a child subreaper and forks the group's anchor: a pause()ing leader that
  // ignores SIGTERM, so the group id stays valid (and unreused) until killAll().
  Status open();
  pid_t pgid() const { return pgid_; }

  // Forks, joins the group, redirects output to spec.log, sets PR_SET_PDEATHSIG = SIGKILL, execs
  // (a binary without a directory is looked up in PATH).
  // Returns the record index; an exec failure is an error (and no record).
  Result<std::size_t> spawn(const ChildSpec& spec);
  // As spawn() for each spec, in order, but forks them all before waiting for any exec, so they
  // start together. Records are kept for every child that started; the error is the first one.
  Status spawnAll(const std::vector<ChildSpec>& specs);

  // Reaps every ended child without blocking; returns the indices of records that ended now.
  std::vector<std::size_t> reap();

  void terminate(std::size_t index);      // SIGTERM to one running child
  void killScheduled(std::size_t index);  // SIGKILL to one running child, as the scenario says
  void terminateAll();                    // SIGTERM to the whole group (the anchor ignores it)
  // SIGKILL to the group (to each running child by PID once the anchor is gone, since its group
  // id may then be reused), then reaps every descendant; strays that left the group but were
  // re-parented to the launcher are killed by PID. Waits at most `wait_s`. True when none is left.
  bool killAll(double wait_s);

  bool running(std::size_t index) const { return records_[index].state == ProcessState::kRunning; }
  bool anyRunning() const;
  const std::vector<ProcessRecord>& records() const { return records_; }

 private:
  struct Pending {
    ChildSpec spec;
    pid_t pid = -1;
    int report_fd = -1;  // read end of the exec-report pipe
  };
  Result<Pending> forkChild(const ChildSpec& spec);
  Result<std::size_t> confirm(const Pending& pending);
  double elapsed() const;
  // Reaps one status; false when there are no children at all.
  bool reapOne(bool& reaped, std::vector<std::size_t>& ended);

  pid_t pgid_ = -1;  // = the anchor's pid
  bool anchor_alive_ = false;
  bool closed_ = false;
  std::chrono::steady_clock::time_point opened_;
  std::vector<ProcessRecord> records_;
};

}  // namespace flip::launch
