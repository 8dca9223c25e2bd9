// The sweep's tables (pure): results.csv, one row per run with the cell's settings and every
// summary.json field, and results.md, per cell the mean and standard deviation over its seeds.
#pragma once

#include "flip/scenario/sweep.hpp"
#include "flip/sweep/sweep_dir.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flip::sweep {

struct RunResult {
  const scenario::SweepRun* run = nullptr;
  const RunRecord* record = nullptr;      // null: not flown (yet)
  std::optional<nlohmann::json> summary;  // the run's summary.json, when there is one
};

// Mean and sample standard deviation of the values (NaN when there are none; sd 0 for one).
struct Spread {
  double mean = 0.0;
  double sd = 0.0;
  int n = 0;
};
Spread spreadOf(const std::vector<double>& values);

// Columns: id, cell, label, base, seed, status, exit_code, wall_s, reason, one per setting key
// (the sweep's set, axes or cells, in first-seen order), then every summary key in first-seen
// order. Empty where a value is missing; RFC 4180 quoting.
std::string resultsCsv(const std::vector<RunResult>& results);

struct ReportHeader {
  std::string name;
  std::string sweep_file;
  std::string command;
  std::string machine;  // "2 cores, Intel ..., 24 GiB; load 0.5 at the start"
  std::string started;  // local time
  double wall_s = 0.0;  // the sweep's wall time so far
  int done = 0;
  int total = 0;
};

// Per cell: runs ok of runs, then mean ± sd over its ok runs of the fraction of normal agents at
// their goal, collisions (obstacle + agent), e_dist over the normal agents, planning time, the
// messages dropped, the real-time factor kept and the wall time of a run.
std::string resultsMarkdown(const ReportHeader& header, const std::vector<RunResult>& results);

}  // namespace flip::sweep
