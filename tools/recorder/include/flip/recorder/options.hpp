// flip_recorder's command line (docs/processes.md section 2), through CLI11.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "flip/common/command_line.hpp"
#include "flip/common/result.hpp"

namespace flip::recorder {

struct Options {
  std::filesystem::path scenario;  // --scenario: the run's scenario.yaml (already valid)
  uint32_t domain = 0;             // --domain: the run's DDS domain id
  uint32_t index = 0;              // --index: this participant's index (N + 1 in a run)
  std::filesystem::path run_dir;   // --run-dir: where the files go (must exist)
  bool positions = true;           // --no-positions: skip positions.csv rows
  bool resume = false;             // --resume: a restart; append to the run's files
};

// Every option is required except --no-positions and --resume. Errors name the option:
// "flip_recorder: --domain: Value 300 not in range 0 to 232 ...".
Result<cli::Parsed<Options>> parseOptions(const std::vector<std::string>& args);

}  // namespace flip::recorder
