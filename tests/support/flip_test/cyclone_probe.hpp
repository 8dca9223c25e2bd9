// flip_cyclone_probe (tools/cyclone_probe), the Cyclone DDS reader of a run's trajectories, run
// by a flight test against its live run: started like any child process (own process group,
// ended by its pid), its output in a log file, its one JSON line printed and handed back for the
// test to parse.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "flip_test/child_process.hpp"

namespace flip_test {

struct CycloneProbeRun {
  std::optional<flip::testing::ExitStatus> exit;  // nullopt: still running 60 s after its window
  std::string json_line;                          // its last line that starts with '{', or empty
  std::string output;                             // everything it printed (stdout and stderr)
};

// Reads `seconds` of domain `domain`, whose run has `participants` participant indices.
inline CycloneProbeRun runCycloneProbe(const std::string& probe_bin, int domain,
                                       uint32_t participants, int seconds,
                                       const std::filesystem::path& log) {
  flip::testing::ChildProcess probe(
      {probe_bin, "--domain", std::to_string(domain), "--participants",
       std::to_string(participants), "--seconds", std::to_string(seconds)},
      log);
  CycloneProbeRun r;
  r.exit = probe.waitExit(std::chrono::seconds(seconds + 60));
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    r.output += line + "\n";
    if (!line.empty() && line.front() == '{') r.json_line = line;
  }
  std::printf("flip_cyclone_probe: %s\n", r.json_line.c_str());  // the numbers, in the test's log
  return r;
}

}  // namespace flip_test
