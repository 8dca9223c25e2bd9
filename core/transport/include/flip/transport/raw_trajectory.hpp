// The trajectory's wire fields without any checking, for test tools that must publish malformed
// samples (tools/flip_hostile, tests). Normal code publishes AgentTrajectory.
#pragma once

#include <cstdint>
#include <vector>

namespace flip::transport {

struct RawTrajectory {
  uint32_t agent_id = 0;
  uint32_t seq = 0;
  double stamp = 0.0;                // s, sim clock
  double start_time = 0.0;           // s, sim clock
  std::vector<double> durations;     // s, one per piece
  std::vector<double> coefficients;  // 18 per piece, row-major (6M x 3), ascending powers
  double plan_time_ms = 0.0;
};

}  // namespace flip::transport
