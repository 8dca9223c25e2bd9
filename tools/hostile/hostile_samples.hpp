// The malformed trajectories flip_hostile publishes, one kind per check of the receivers'
// validation, plus raw garbage datagrams for the UDP ports themselves.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "flip/transport/raw_trajectory.hpp"

namespace flip::tools {

enum class HostileKind {
  kNaN,        // a NaN coefficient
  kWrongSize,  // 17 coefficients per piece
  kNegativeDuration,
  kAbsurdStart,  // start time 1e12 s
  kOversized,    // 200 pieces
  kWrongKey,     // agent_id of another agent
  kStale,        // a sequence number below one already published
  kNotAnAgent,   // published by a participant of the run that is not an agent (unauthorized)
  kGarbage,      // random bytes after an RTPS header, straight to the UDP ports
};
inline constexpr int kHostileKindCount = 9;

const char* toString(HostileKind kind);
std::optional<HostileKind> parseHostileKind(const std::string& name);

// A well-formed trajectory of `agent` starting at `sim_time`, the base of every hostile kind.
transport::RawTrajectory validTrajectory(uint32_t agent, uint32_t seq, double sim_time);

// The trajectory sample of `kind` (not kGarbage): `agent` is the impersonated agent, `seq` a
// fresh sequence number (kStale replaces it by 1).
transport::RawTrajectory hostileTrajectory(HostileKind kind, uint32_t agent, uint32_t agent_count,
                                           uint32_t seq, double sim_time);

// A datagram with a valid RTPS header claiming `claimed_index`, then `size` random bytes.
std::vector<uint8_t> garbageDatagram(uint32_t claimed_index, size_t size, std::mt19937_64& rng);

}  // namespace flip::tools
