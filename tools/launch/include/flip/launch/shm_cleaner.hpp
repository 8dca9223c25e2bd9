// Removal of the Fast DDS shared-memory files (fastrtps_*, sem.fastrtps_*, fast_datasharing_*) a
// run left in /dev/shm when a process crashed: only files that appeared while the run lasted,
// belong to this user and no live process maps or holds open. Files of other runs, users or PID
// namespaces (whose processes /proc does not show) were there before, or are not ours. The same
// rules remove the run's distance field cache files (flip-esdf-*, agent/esdf_cache.hpp).
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace flip::launch {

struct ShmCleanReport {
  int removed = 0;         // stale Fast DDS files unlinked
  int caches_removed = 0;  // distance field cache files of the run unlinked
  int in_use = 0;          // matching files kept because a live process maps or opened them
  std::vector<std::string> errors;  // files that could not be removed, with the reason
};

// True for the names Fast DDS 2.9 creates: fastrtps_*, sem.fastrtps_*, fast_datasharing_*.
bool isFastDdsShmName(std::string_view name);

// True for the agents' distance field cache files: flip-esdf-*.
bool isFieldCacheName(std::string_view name);

// The Fast DDS and cache file names in `dir` now: take it before the run starts.
std::set<std::string> shmSnapshot(const std::filesystem::path& dir = "/dev/shm");

// Call when none of the run's processes is alive. Removes the Fast DDS files that are not in
// `before`, are owned by this user and that no process maps or holds open (a /proc scan of maps
// and fd); `dir` is /dev/shm except in tests.
ShmCleanReport cleanStaleShm(const std::set<std::string>& before,
                             const std::filesystem::path& dir = "/dev/shm");

}  // namespace flip::launch
