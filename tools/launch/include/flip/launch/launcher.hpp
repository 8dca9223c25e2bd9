// flip_launch's commands: `check` (validate and list every problem) and `run` (validate, reserve a
// domain, create the run directory, supervise the processes, print the summary).
#pragma once

#include "flip/launch/options.hpp"
#include "flip/scenario/loader.hpp"

#include <ostream>

namespace flip::launch {

// Child binaries next to flip_launch in the build tree: <dir>/../sim_world/flip_world,
// <dir>/flip_recorder, <dir>/../agent/flip_agent, where <dir> holds the running executable.
struct ChildBinaries {
  std::filesystem::path world;
  std::filesystem::path recorder;
  std::filesystem::path agent;
};
ChildBinaries resolveBinaries(const LaunchOptions& options);

// What `flip check` checks: the scenario with its overrides (every problem), then its agents'
// start and goal positions against the map the world will build from it. The error lists every
// problem, one per line, each ending in a newline.
Result<scenario::Scenario> loadChecked(const std::filesystem::path& file,
                                       const std::vector<scenario::Override>& overrides);

// Sim s between a plan's instant and its start (planner replan_lead_s), which the summary's
// overload warning holds the agents' plan times against; 0 in lockstep, where the world waits
// for the plans.
double planLead(const scenario::Scenario& s);

// The scenario of `options` (file, --set, --agents, --secure, --peers) through loadChecked.
Result<scenario::Scenario> loadForRun(const LaunchOptions& options);

// Executes options.command; returns the process exit status (flip_launch --help lists them).
int runLauncher(const LaunchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace flip::launch
