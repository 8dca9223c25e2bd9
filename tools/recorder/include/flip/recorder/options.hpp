// flip_recorder's command line (docs/processes.md section 2).
#pragma once

#include "flip/common/result.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace flip::recorder {

struct Options {
  std::filesystem::path scenario;  // --scenario: the run's scenario.yaml (already valid)
  uint32_t domain = 0;             // --domain: the run's DDS domain id
  uint32_t index = 0;              // --index: this participant's index (N + 1 in a run)
  std::filesystem::path run_dir;   // --run-dir: where the files go (must exist)
  bool positions = true;           // --no-positions: skip positions.csv rows
};

inline constexpr const char* kUsage =
    "usage: flip_recorder --scenario FILE --domain D --index K --run-dir DIR [--no-positions]\n";

// Every argument is required except --no-positions. Errors name the argument:
// "flip_recorder: --domain: expected an integer in [0, 232], got x".
Result<Options> parseOptions(const std::vector<std::string>& args);

}  // namespace flip::recorder
