// flip_agent's command line (docs/processes.md section 2), through CLI11:
//   flip_agent --scenario RUN/scenario.yaml --domain D --index K --agent-id K --run-dir RUN
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

namespace flip::agent {

struct AgentOptions {
  std::filesystem::path scenario;  // the run's scenario.yaml
  uint32_t domain = 0;             // DDS domain of the run
  uint32_t index = 0;              // participant index (must equal agent_id: RunLayout)
  uint32_t agent_id = 0;
  std::filesystem::path run_dir;
  // A restarted process (--rejoin): its body is flying, so it starts from its position in the
  // world's ground truth, and publishes nothing before it has it.
  bool rejoin = false;
  // Share the distance field with the host's other agents (esdf_cache.hpp); main() turns it off
  // when FLIP_ESDF_CACHE=0 is in the environment (comparison runs).
  bool esdf_cache = true;
};

// Every option but --rejoin is required (flip_launch always gives them all); errors name the
// option.
Result<cli::Parsed<AgentOptions>> parseAgentOptions(const std::vector<std::string>& args);

}  // namespace flip::agent
