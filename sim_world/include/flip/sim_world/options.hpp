// Command line of flip_world (docs/processes.md section 2), through CLI11:
//   flip_world --scenario RUN/scenario.yaml --domain D --index N --run-dir RUN
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

namespace flip::sim_world {

struct WorldOptions {
  std::string scenario;  // the run's scenario.yaml
  uint32_t domain = 0;   // DDS domain id of the run
  uint32_t index = 0;    // this participant's index: must be agents.count (protocol::RunLayout)
  std::string run_dir;   // where ready.json goes
  bool resume = false;   // --resume: a restart; take up world_state.json and fly on
};

// Every option is required, once, but --resume. Errors name the option ("flip_world: --domain:
// Value 300 not in range 0 to 232 ..."); --help gives the usage text.
Result<cli::Parsed<WorldOptions>> parseWorldOptions(const std::vector<std::string>& args);

}  // namespace flip::sim_world
