// Flies a sweep's runs as ordinary flip_launch flights, `jobs` at a time, each flip_launch a child
// in the sweep's process group (it puts its own swarm in a group of its own). Records every run as
// it ends; a failed or timed-out run does not stop the sweep. SIGINT/SIGTERM/SIGHUP: the running
// flights are stopped (flip_launch tears its swarm down), left without a record (--resume flies
// them again) and the sweep returns.
#pragma once

#include "flip/scenario/sweep.hpp"
#include "flip/sweep/sweep_dir.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <regex>
#include <vector>

namespace flip::sweep {

struct RunnerParams {
  std::filesystem::path launch_bin;  // flip_launch
  int jobs = 1;
  std::optional<double> timeout_s;  // flip_launch --timeout (else each scenario's timeout_s)
  // flip_launch ends its own flight at the timeout; past it by this much the sweep stops it.
  double watchdog_margin_s = 120.0;
  double stop_grace_s = 30.0;      // wall s a stopped flip_launch gets before SIGKILL
  bool retry_failed = false;       // fly runs recorded as failed or timed out again
  std::optional<std::regex> only;  // fly only the runs whose id matches
  bool tty = false;                // progress rewritten in place
  double progress_period_s = 30.0;
  std::function<void()> after_each;  // called after each record (the results are rewritten)
};

struct RunnerReport {
  int flown = 0;  // runs that ended with a record in this invocation
  int ok = 0;
  int failed = 0;     // failed or timed out (of all records, not just this invocation's)
  int remaining = 0;  // runs without a record at the end
  int signal = 0;     // the stop signal, 0 = none
  double wall_s = 0.0;
};

// The runs still to fly: selected by `only` (all when empty), without a record or (retry_failed)
// with a failed one.
std::vector<const scenario::SweepRun*> pendingRuns(const std::vector<scenario::SweepRun>& runs,
                                                   const SweepDir& dir, bool retry_failed,
                                                   const std::optional<std::regex>& only = {});

RunnerReport runSweep(SweepDir& dir, const std::vector<scenario::SweepRun>& runs,
                      const RunnerParams& params, std::ostream& out);

}  // namespace flip::sweep
