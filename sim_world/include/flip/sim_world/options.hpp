// Command line of flip_world (docs/processes.md section 2):
//   flip_world --scenario RUN/scenario.yaml --domain D --index N --run-dir RUN
#pragma once

#include "flip/common/result.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace flip::sim_world {

struct WorldOptions {
  std::string scenario;  // the run's scenario.yaml
  uint32_t domain = 0;   // DDS domain id of the run
  uint32_t index = 0;    // this participant's index: must be agents.count (protocol::RunLayout)
  std::string run_dir;   // where ready.json goes
};

// Every argument is required, once. Errors name the argument ("--domain: expected an integer in
// [0, 232], got 'x'"); "--help" gives an Error whose message is the usage text.
Result<WorldOptions> parseWorldOptions(const std::vector<std::string>& args);

const char* worldUsage();

}  // namespace flip::sim_world
