// flip_launch command-line parsing.
#include "flip/launch/options.hpp"

#include <charconv>
#include <cmath>

namespace flip::launch {
namespace {

Error usageError(const std::string& what) { return Error{"flip_launch: " + what}; }

std::optional<double> toNumber(const std::string& text) {
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<int> toInt(const std::string& text) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::string usage() {
  return "usage: flip_launch run SCENARIO [--agents N] [--out DIR] [--set key=value ...]\n"
         "                              [--timeout S] [--grace S] [--domain D] [--quiet]\n"
         "       flip_launch check SCENARIO [--agents N] [--set key=value ...]\n"
         "\n"
         "run    validates SCENARIO, starts flip_world, flip_recorder and N flip_agent processes "
         "in\n"
         "       one process group, shows progress, enforces the wall timeout, tears everything\n"
         "       down and prints the summary. Exit: 0 ok, 1 a process crashed or failed to start,\n"
         "       2 invalid scenario or usage, 3 timed out, 128+signal when interrupted.\n"
         "check  validates SCENARIO only and lists every problem (exit 2 when there are any).\n"
         "\n"
         "--set key=value   override a scenario field by dotted path (agents.count=40,\n"
         "                  network.default.loss=0.2, faults[0].at_s=5); see "
         "docs/scenario_format.md\n"
         "--agents N        same as --set agents.count=N\n"
         "--out DIR         run directory (default runs/<name>-<YYYYmmdd-HHMMSS>)\n"
         "--timeout S       wall-clock limit in seconds (default: the scenario's timeout_s)\n"
         "--grace S         seconds between SIGTERM and SIGKILL at teardown (default 5)\n"
         "--domain D        DDS domain id 0..115 (default: the first free one in 1..19, locked)\n"
         "--lock-dir DIR    where domain locks live (default /tmp/flip-domains)\n"
         "--world-bin P, --recorder-bin P, --agent-bin P   child binaries (default: the build "
         "tree)\n"
         "--quiet           no progress line\n";
}

Result<LaunchOptions> parseCommandLine(const std::vector<std::string>& args) {
  LaunchOptions o;
  if (args.empty() || args[0] == "help" || args[0] == "-h" || args[0] == "--help") return o;
  if (args[0] == "run") {
    o.command = Command::kRun;
  } else if (args[0] == "check") {
    o.command = Command::kCheck;
  } else {
    return usageError("unknown command '" + args[0] + "' (expected run or check)");
  }
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    const auto value = [&]() -> const std::string& { return args[++i]; };
    if (a.rfind("--", 0) != 0) {
      if (!o.scenario.empty()) return usageError("unexpected argument '" + a + "'");
      o.scenario = a;
      continue;
    }
    if (a == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (!has_value) return usageError(a + ": expected a value");
    if (a == "--set") {
      o.sets.push_back(value());
    } else if (a == "--agents") {
      const auto n = toInt(value());
      if (!n || *n < 1) return usageError("--agents: expected an integer >= 1, got " + args[i]);
      o.agents = n;
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--timeout" || a == "--grace") {
      const auto s = toNumber(value());
      if (!s || *s <= 0.0) return usageError(a + ": expected seconds > 0, got " + args[i]);
      if (a == "--timeout") {
        o.timeout_s = *s;
      } else {
        o.grace_s = *s;
      }
    } else if (a == "--domain") {
      const auto d = toInt(value());
      if (!d || *d < 0 || *d > 115) return usageError("--domain: expected 0..115, got " + args[i]);
      o.domain = d;
    } else if (a == "--lock-dir") {
      o.lock_dir = value();
    } else if (a == "--world-bin") {
      o.world_bin = value();
    } else if (a == "--recorder-bin") {
      o.recorder_bin = value();
    } else if (a == "--agent-bin") {
      o.agent_bin = value();
    } else {
      return usageError("unknown option '" + a + "'");
    }
  }
  if (o.scenario.empty()) return usageError("missing SCENARIO (a .yaml file)");
  return o;
}

}  // namespace flip::launch
