// Argument parsing of flip_world.
#include "flip/sim_world/options.hpp"

#include <charconv>
#include <map>

namespace flip::sim_world {
namespace {

bool parseIndex(const std::string& text, uint32_t max, uint32_t& out) {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty() || value > max) {
    return false;
  }
  out = static_cast<uint32_t>(value);
  return true;
}

}  // namespace

const char* worldUsage() {
  return "usage: flip_world --scenario RUN/scenario.yaml --domain D --index N --run-dir RUN\n"
         "  the FLIP world process: sim clock, obstacle map, ground truth, collisions, faults\n"
         "  (started by flip_launch; see docs/processes.md and docs/runtime.md)";
}

Result<WorldOptions> parseWorldOptions(const std::vector<std::string>& args) {
  std::map<std::string, std::string> given;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      return Error{worldUsage()};
    }
    if (a != "--scenario" && a != "--domain" && a != "--index" && a != "--run-dir") {
      return Error{a + ": unknown argument\n" + worldUsage()};
    }
    if (i + 1 >= args.size()) {
      return Error{a + ": missing value"};
    }
    if (!given.emplace(a, args[i + 1]).second) {
      return Error{a + ": given twice"};
    }
    ++i;
  }
  for (const char* required : {"--scenario", "--domain", "--index", "--run-dir"}) {
    if (given.count(required) == 0) {
      return Error{std::string(required) + ": required\n" + worldUsage()};
    }
  }
  WorldOptions o;
  o.scenario = given["--scenario"];
  o.run_dir = given["--run-dir"];
  if (!parseIndex(given["--domain"], 232, o.domain)) {
    return Error{"--domain: expected an integer in [0, 232], got '" + given["--domain"] + "'"};
  }
  if (!parseIndex(given["--index"], 100000, o.index)) {
    return Error{"--index: expected a non-negative integer, got '" + given["--index"] + "'"};
  }
  return o;
}

}  // namespace flip::sim_world
