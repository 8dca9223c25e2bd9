// The planner's distance field from the world's map sample: the OctoMap bytes decoded and turned
// into a signed ESDF over the map's bounds plus a margin, floor at z = 0 and ceiling at the top.
// Pure (no DDS); docs/world.md gives the memory per agent at each resolution.
#pragma once

#include <memory>

#include "flip/common/result.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/world/esdf.hpp"

namespace flip::agent {

inline constexpr double kEsdfResolutionM = 0.2;  // m per cell (about 3 MiB for smoke20's map)
inline constexpr double kEsdfMarginM = 4.0;      // m of free space mapped around the bounds

// The grid an agent builds for `map`: corners on multiples of `resolution_m`, covering the map
// bounds widened by kEsdfMarginM in x and y, from the floor to max(top, 1 m).
world::EsdfParams esdfParamsFor(const protocol::ObstacleMap& map,
                                double resolution_m = kEsdfResolutionM);

// Decodes and builds; errors name the cause ("rt/flip/map: ...", "ESDF not built: too_large").
Result<std::unique_ptr<world::EsdfMap>> buildObstacleField(const protocol::ObstacleMap& map);

}  // namespace flip::agent
