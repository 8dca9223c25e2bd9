// Command line of flip_launch, through CLI11: `run SCENARIO [options]`, `check SCENARIO [options]`,
// `help`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

namespace flip::launch {

enum class Command { kRun, kCheck };

struct LaunchOptions {
  Command command = Command::kRun;
  std::filesystem::path scenario;            // the YAML file as given
  std::vector<std::string> sets;             // --set key=value, in order
  std::optional<int> agents;                 // --agents N (same as --set agents.count=N)
  std::optional<std::filesystem::path> out;  // --out DIR; default runs/<name>-<timestamp>
  std::optional<double> timeout_s;           // --timeout S (wall); default the scenario's timeout_s
  double grace_s = 5.0;       // --grace S: SIGTERM -> SIGKILL wait at teardown, wall seconds
  std::optional<int> domain;  // --domain D: use this DDS domain id (still locked); else picked
  std::filesystem::path lock_dir = "/tmp/flip-domains";  // --lock-dir: domain id lock files
  // Child binaries (--world-bin, --recorder-bin, --agent-bin); empty = next to flip_launch:
  // ../sim_world/flip_world, flip_recorder, ../agent/flip_agent.
  std::filesystem::path world_bin;
  std::filesystem::path recorder_bin;
  std::filesystem::path agent_bin;
  bool quiet = false;   // --quiet: no progress line, only events and the summary
  bool secure = false;  // --secure: same as --set security=true (DDS-Security)
  // A run across hosts (docs/processes.md, "Across hosts"). --part K/P with --peers A1,...,AP
  // starts host K's share of the run (1-based) and sets network.hosts; --hosts FILE starts every
  // part where the file says (over ssh) and merges their run directories.
  std::optional<std::pair<int, int>> part;          // --part K/P: K, P
  std::vector<std::string> peers;                   // --peers: one IPv4 address per part, in order
  std::optional<std::filesystem::path> hosts_file;  // --hosts FILE
  // --stop-on-eof: end of standard input stops the run like SIGHUP (how --hosts stops a part).
  bool stop_on_eof = false;
  int agent_nice = 19;  // --agent-nice N: added to every agent process's nice value
};

// Parses argv (without the program name); no arguments, `help`, -h and --help give the usage.
// Errors name the option: "flip_launch: --agents: Value 0 not in range 1 to 1000 ...".
Result<cli::Parsed<LaunchOptions>> parseCommandLine(const std::vector<std::string>& args);

}  // namespace flip::launch
