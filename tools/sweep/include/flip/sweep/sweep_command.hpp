// flip_sweep's command line and its one command: check a sweep file, fly its missing runs, write
// results.csv and results.md (docs/experiments.md). Exit: 0 every run ok, 1 some run failed or
// timed out (the results still hold it), 2 invalid sweep file or usage, 128+signal interrupted.
#pragma once

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace flip::sweep {

struct SweepOptions {
  std::filesystem::path sweep_file;
  std::optional<std::filesystem::path> out;  // default sweeps/<name>-<YYYYmmdd-HHMMSS>
  bool resume = false;                       // continue the sweep in --out
  bool retry_failed = false;                 // with --resume: fly failed runs again too
  bool check = false;                        // validate only
  std::string only;                          // a regular expression: fly only the matching ids
  std::optional<int> jobs;                   // flights side by side (else the file's `jobs`)
  std::optional<double> timeout_s;           // per flight (else the file's, else the scenario's)
  std::filesystem::path launch_bin;          // empty: flip_launch beside flip_sweep
  std::filesystem::path project_root;        // relative bases are looked up here second
  std::string command_line;                  // as typed, for results.md
};

Result<cli::Parsed<SweepOptions>> parseSweepCommandLine(const std::vector<std::string>& args);

int runSweepCommand(const SweepOptions& options, std::ostream& out, std::ostream& err);

}  // namespace flip::sweep
