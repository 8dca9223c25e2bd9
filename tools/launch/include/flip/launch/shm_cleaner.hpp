// Removal of stale Fast DDS shared-memory files (fastrtps_*, sem.fastrtps_*, fast_datasharing_*)
// that crashed runs leave in /dev/shm; a file any live process maps or holds open is kept.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace flip::launch {

struct ShmCleanReport {
  int removed = 0;  // stale files unlinked
  int in_use = 0;   // matching files kept because a live process maps or opened them
  std::vector<std::string> errors;  // files that could not be removed, with the reason
};

// True for the names Fast DDS 2.9 creates: fastrtps_*, sem.fastrtps_*, fast_datasharing_*.
bool isFastDdsShmName(std::string_view name);

// Call only when none of the launcher's own DDS processes is alive. Scans /proc (maps and fd of
// every process it can read) to spare files of other runs; `dir` is /dev/shm except in tests.
ShmCleanReport cleanStaleShm(const std::filesystem::path& dir = "/dev/shm");

}  // namespace flip::launch
