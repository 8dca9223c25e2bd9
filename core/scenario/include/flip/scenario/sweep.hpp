// Sweep files (docs/experiments.md): a grid of scenario overrides times a list of seeds, each
// combination one ordinary flight. Parsing is pure (text in, spec and problems out); expandSweep
// lists the runs (flip::sweep::checkRuns then checks each run's scenario before any flight).
// Problems read "<source>: <field>: <reason>", as for scenarios.
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/loader.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace flip::scenario {

// One `key: value` of an axis, a cell or the fixed `set`: a --set path and its YAML value as
// flow text ("0.3", "[0, 0, 2.5]", "{p_good_to_bad: 0.02, ...}").
struct SweepSetting {
  std::string key;
  std::string value;
  std::string field;  // where it came from in the sweep file, for messages: "axes.agents.count[1]"
  bool operator==(const SweepSetting&) const = default;
};

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // YAML flow text, in the file's order
  bool operator==(const SweepAxis&) const = default;
};

struct SweepSpec {
  std::string name;                              // names the default output directory
  std::vector<std::filesystem::path> bases;      // base scenarios, resolved (absolute)
  std::vector<std::string> base_labels;          // their file stems, unique ("smoke20", "cube60")
  std::vector<SweepAxis> axes;                   // a full grid over these, first axis outermost
  std::vector<std::vector<SweepSetting>> cells;  // or these explicit cells (never both)
  std::vector<SweepSetting> set;                 // applied to every run, before the cell's own
  std::vector<std::uint64_t> seeds;              // scenario seeds: each cell flies once per seed
  std::optional<double> timeout_s;               // wall limit per flight (else the scenario's)
  int jobs = 1;                                  // flights side by side (--jobs overrides)
  bool operator==(const SweepSpec&) const = default;
};

// One flight of the sweep.
struct SweepRun {
  std::string id;     // unique, a valid directory name: "003-loss=0.3_latency_ms=100-s2"
  int cell = 0;       // index into the cell list (bases x grid or explicit cells)
  std::string label;  // the cell's settings, "base=smoke20 loss=0.3 latency_ms=100"
  std::filesystem::path base;
  std::string base_label;
  std::vector<SweepSetting> settings;  // the cell's own (axis values or an explicit cell)
  std::uint64_t seed = 0;
  double scenario_timeout_s = 0.0;  // the run's scenario's timeout_s (sweep::checkRuns fills it)
  // --set arguments in order: the fixed set, the cell's settings, then seed=<seed>.
  std::vector<Override> overrides() const;
};

// Sweeps larger than this are refused: a typo in an axis should not queue a week of flights.
inline constexpr std::size_t kMaxSweepRuns = 20000;

struct SweepParseInput {
  std::string text;
  std::string source;                  // the path as the user typed it, for messages
  std::filesystem::path sweep_dir;     // relative bases resolve against it first,
  std::filesystem::path project_root;  // then against the project root
  std::string default_name;            // when the file has no `name`
};

struct SweepParseOutcome {
  std::optional<SweepSpec> spec;
  std::vector<Problem> problems;
};

// Parses and checks the file's own fields (not the scenarios: see sweep::checkRuns); reports every
// problem. Reads the file system only to find the base scenarios.
SweepParseOutcome parseSweep(const SweepParseInput& input);

// Reads and parses a sweep file (a regular file of at most kMaxScenarioBytes).
Result<SweepSpec> loadSweep(const std::filesystem::path& file,
                            const std::filesystem::path& project_root);

// The runs of a sweep, cell by cell, seeds innermost.
std::vector<SweepRun> expandSweep(const SweepSpec& spec);

}  // namespace flip::scenario
