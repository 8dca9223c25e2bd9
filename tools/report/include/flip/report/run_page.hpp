// A run directory (docs/metrics.md, "Files in the run directory") as the data of its report page
// (window.FLIP_REPORT, kind "run"; docs/report.md): the summary, plot series, events, the
// per-agent table and the replay. Files that are missing (a run that crashed early) leave their
// section empty with a warning; only a directory with neither summary.json nor metrics.csv is an
// error.
#pragma once

#include "flip/common/result.hpp"
#include "flip/report/replay.hpp"
#include "flip/report/scene.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace flip::report {

struct RunPageOptions {
  std::size_t max_series_points = 2000;  // per plot series (bucket min/max for the distances)
  double planning_bucket_s = 0.5;        // sim s per planning-time point
  std::size_t max_agent_frames = kMaxReplayAgentFrames;
  std::size_t max_voxels = kMaxReplayVoxels;
  bool replay = true;   // false: no positions, map or ghost (a much smaller page)
  std::string up_href;  // link back to the sweep or overview page; empty: none
  std::string generated_utc;
};

struct RunPage {
  std::string id;     // the run directory's name
  std::string title;  // the scenario's name, else the id
  nlohmann::json data;
  std::vector<std::string> warnings;  // "positions.csv: missing: no replay"
};

// True when `dir` holds a run's summary.json or metrics.csv.
bool isRunDir(const std::filesystem::path& dir);

Result<RunPage> buildRunPage(const std::filesystem::path& run_dir, const RunPageOptions& options);

// The headline numbers of a page's summary for an overview or a sweep's run list.
nlohmann::json headline(const nlohmann::json& summary);

}  // namespace flip::report
