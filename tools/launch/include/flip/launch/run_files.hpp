// The run directory: its layout, creation, atomic writes, and the JSON files the launcher reads
// (ready.json from the world, progress.json and summary.json from the recorder) or writes
// (processes.json). The contract is docs/processes.md.
#pragma once

#include "flip/common/result.hpp"
#include "flip/launch/process_group.hpp"

#include <nlohmann/json.hpp>

#include <ctime>
#include <filesystem>
#include <optional>
#include <string>

namespace flip::launch {

struct RunPaths {
  std::filesystem::path dir;
  std::filesystem::path scenario() const { return dir / "scenario.yaml"; }
  std::filesystem::path logs() const { return dir / "logs"; }
  std::filesystem::path log(const std::string& name) const { return logs() / (name + ".log"); }
  std::filesystem::path ready() const { return dir / "ready.json"; }
  std::filesystem::path progress() const { return dir / "progress.json"; }
  std::filesystem::path summary() const { return dir / "summary.json"; }
  std::filesystem::path processes() const { return dir / "processes.json"; }
};

// `out` when given (it must not exist or be empty), else runs/<name>-<YYYYmmdd-HHMMSS> (local
// time of `now`, with -2, -3, ... when taken). Creates the directory and logs/; the returned
// path is absolute, so children may change directory.
Result<RunPaths> createRunDir(const std::optional<std::filesystem::path>& out,
                              const std::string& name, std::time_t now);

// Writes `text` to a temporary file beside `path`, then renames it over `path`.
Status writeFileAtomically(const std::filesystem::path& path, const std::string& text);

// The parsed file, or nothing when it is missing or not (yet) valid JSON.
std::optional<nlohmann::json> readJson(const std::filesystem::path& path);

// Facts about the run that processes.json carries besides the per-process records.
struct RunInfo {
  std::string scenario_name;
  int domain = -1;
  pid_t pgid = -1;
  pid_t launcher_pid = -1;
  std::string outcome = "running";  // RunOutcome name once the run is over
  int interrupted_by = 0;           // signal number, 0 = none
};
nlohmann::json processesJson(const RunInfo& info, const std::vector<ProcessRecord>& records);

// One status line: "discovering 12 s" before ready, then "flying  sim 12.3/45 s  rtf 0.98  e_dist
// 0.412  collisions 0  wall 15 s" from progress.json (missing values print as "-").
std::string statusLine(bool ready, const std::optional<nlohmann::json>& progress, double wall_s,
                       double duration_s, int failures);

// "<name> crashed: exit code 3" / "... killed by signal 6 (SIGABRT)" / "... did not stop ...".
std::string describeEnd(const ProcessRecord& record);

// summary.json as an aligned two-column table; the keys first, in their order.
std::string summaryTable(const nlohmann::json& summary);
// A warning when the agents' plans took longer on average than the replanning lead, in sim time
// (t_plan_mean_ms x real_time_factor against replan_lead_s): the clock ran faster than the agents
// could plan, and their plans started before they were sent. Empty otherwise.
std::string overloadWarning(const nlohmann::json& summary, double replan_lead_s);

}  // namespace flip::launch
