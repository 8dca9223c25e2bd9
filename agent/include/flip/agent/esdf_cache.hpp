// One distance field per host instead of one per agent: the first agent that needs the field of
// a map builds it and writes it to a file; every other agent of the host waits on the file's lock
// and maps it read-only, so the build (seconds of CPU at 240 agents) runs once and the values'
// pages are shared. Keyed by the map's bytes and the grid, so another map or grid is another
// file. The launcher removes the files of a run when it ends (docs/world.md, "Distance field").
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "flip/common/result.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/world/esdf.hpp"

namespace flip::agent {

// Where the files go: /dev/shm when it is a writable directory, else the temporary directory.
std::filesystem::path defaultEsdfCacheDir();
// "flip-esdf-<16 hex digits>": the key of `map` with the grid esdfParamsFor(map) gives it.
std::string esdfCacheName(const protocol::ObstacleMap& map);

struct CachedField {
  std::unique_ptr<world::EsdfMap> field;
  bool built_here = false;  // this process built it (a miss); false: mapped another's file
};

// The field of `map` from the cache in `dir`, building and storing it when absent or unreadable.
// Errors: the map's own (buildObstacleField's); a cache that cannot be written falls back to a
// field of this process's own (the run goes on, only without sharing).
Result<CachedField> cachedObstacleField(const protocol::ObstacleMap& map,
                                        const std::filesystem::path& dir);
// The field of `map` built by this process alone, without the cache (FLIP_ESDF_CACHE=0).
Result<CachedField> ownObstacleField(const protocol::ObstacleMap& map);

}  // namespace flip::agent
