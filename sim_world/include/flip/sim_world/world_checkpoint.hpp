// The world's checkpoint (run directory, world_state.json): what a restarted world
// (flip_world --resume) takes up. Written only by runs that schedule a world restart
// (docs/runtime.md, "World and recorder restarts"). Pure: text in, text out.
#pragma once

#include "flip/common/result.hpp"
#include "flip/sim_world/world_sim.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace flip::sim_world {

struct WorldCheckpoint {
  WorldSnapshot sim;      // the last tick's state (its tick number inside)
  double sim_time = 0.0;  // s: that tick's time
  double wall_s = 0.0;    // s on CLOCK_MONOTONIC (one host: shared by the world's lives) at it
  double real_time_factor = 1.0;
  uint32_t event_seq = 0;  // the last numbers the world gave
  uint32_t command_seq = 0;
  uint64_t clock_tick = 0;
};

std::string toJson(const WorldCheckpoint& checkpoint);
// Errors name the field ("world_state.json: tracks[3].current.coeffs: ..."); `agents` is the
// scenario's agent count, which the checkpoint must match.
Result<WorldCheckpoint> checkpointFromJson(std::string_view text, size_t agents,
                                           const std::string& source);

// The tick a restarted world goes on at, `wall_s` later: the checkpoint's sim time plus the time
// the swarm flew on its own clocks meanwhile (SimClockFollower: the real-time factor), rounded up
// to a tick and after the checkpoint's.
uint64_t resumeTick(const WorldCheckpoint& checkpoint, double wall_s, double tick_hz);

}  // namespace flip::sim_world
