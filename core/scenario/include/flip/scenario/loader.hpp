// Loading, overriding, validating and writing scenario files. Every problem is reported, one per
// line, as "<source>: <field>: <reason>" where source is the file or the --set argument at fault.
#pragma once

#include "flip/common/result.hpp"
#include "flip/scenario/scenario.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace flip::scenario {

// One `--set key=value` argument: a dotted path (`agents.count`, `faults[1].at_s`) and a YAML value
// (`40`, `0.2`, `heart`, `[0, 0, 2]`).
struct Override {
  std::string argument;  // the text as given, for messages
  std::string path;
  std::string value;
  // Who gave it, in messages; empty: "--set <argument>" (a sweep names its file and field).
  std::string source;
};

// Splits "key=value"; the error names the argument ("--set agents.count: expected key=value").
Result<Override> parseOverride(const std::string& argument);

struct Problem {
  std::string source;  // file as given, or "--set key=value"
  std::string field;   // dotted path, e.g. "agents.count" or "faults[2].at_s"; empty for syntax
  std::string reason;  // e.g. "expected an integer >= 1, got -3"
  std::string toString() const;  // "<source>: <field>: <reason>"
};

// Result of parsing: the scenario when problems is empty.
struct ParseOutcome {
  std::optional<Scenario> scenario;
  std::vector<Problem> problems;
};

struct ParseInput {
  std::string text;                 // YAML document
  std::string source;               // name used in messages (the path as the user typed it)
  std::filesystem::path base_dir;   // relative paths in the file (octomap_file) resolve against it
  std::string default_name;         // used when the file has no `name`
  std::vector<Override> overrides;  // applied in order, before validation
};

// Parses, applies overrides, validates field by field and across fields; collects every problem.
// Pure: no file access (an octomap_file is made absolute but not checked for existence).
ParseOutcome parseScenario(const ParseInput& input);

// A scenario file is a regular file of at most this many bytes (1024 agents' explicit points and
// commands fit in a small fraction of it); a FIFO, a device or a huge file is refused unread.
inline constexpr std::uintmax_t kMaxScenarioBytes = std::uintmax_t{4} << 20;

// Reads `file`, parses it with the overrides and also checks that a referenced octomap_file is a
// regular OctoMap file (by its first line; the map itself is read by the world).
// The error message lists every problem, one per line.
Result<Scenario> loadScenario(const std::filesystem::path& file,
                              const std::vector<Override>& overrides = {});

// Fully resolved YAML (every field explicit, absolute paths) that loads back to an equal Scenario.
std::string toYaml(const Scenario& scenario);

}  // namespace flip::scenario
