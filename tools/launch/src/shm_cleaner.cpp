// Stale Fast DDS /dev/shm files: a name filter, a /proc scan for files in use, and removal.
#include "flip/launch/shm_cleaner.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <system_error>

namespace flip::launch {
namespace {

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// Every path under `dir` that some live process maps (shared memory, semaphores) or holds open
// (Fast DDS's robust lock files).
std::set<std::string> pathsInUse(const std::filesystem::path& dir) {
  std::set<std::string> used;
  const std::string prefix = dir.string() + "/";
  std::error_code ec;
  for (const auto& proc : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(proc.path() / "maps");
    std::string line;
    while (std::getline(maps, line)) {
      const std::size_t at = line.find(prefix);
      if (at == std::string::npos) continue;
      std::string path = line.substr(at);
      if (const std::size_t del = path.find(" (deleted)"); del != std::string::npos) {
        path.resize(del);
      }
      used.insert(path);
    }
    std::error_code fd_ec;
    for (const auto& fd : std::filesystem::directory_iterator(proc.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      const auto target = std::filesystem::read_symlink(fd.path(), link_ec);
      if (!link_ec && startsWith(target.string(), prefix)) used.insert(target.string());
    }
  }
  return used;
}

}  // namespace

bool isFastDdsShmName(std::string_view name) {
  return startsWith(name, "fastrtps_") || startsWith(name, "sem.fastrtps_") ||
         startsWith(name, "fast_datasharing_");
}

bool isFieldCacheName(std::string_view name) { return startsWith(name, "flip-esdf-"); }

std::set<std::string> shmSnapshot(const std::filesystem::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (isFastDdsShmName(name) || isFieldCacheName(name)) names.insert(name);
  }
  return names;
}

ShmCleanReport cleanStaleShm(const std::set<std::string>& before,
                             const std::filesystem::path& dir) {
  ShmCleanReport report;
  std::vector<std::filesystem::path> candidates;
  for (const std::string& name : shmSnapshot(dir)) {
    struct stat st {};
    const std::filesystem::path path = dir / name;
    if (before.count(name) != 0) continue;
    if (lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != geteuid()) continue;
    candidates.push_back(path);
  }
  if (candidates.empty()) return report;
  const std::set<std::string> used = pathsInUse(dir);
  for (const auto& path : candidates) {
    if (used.count(path.string()) != 0) {
      ++report.in_use;
      continue;
    }
    std::error_code rm_ec;
    if (std::filesystem::remove(path, rm_ec)) {
      ++(isFieldCacheName(path.filename().string()) ? report.caches_removed : report.removed);
    } else if (rm_ec) {
      report.errors.push_back(path.string() + ": " + rm_ec.message());
    }
  }
  return report;
}

}  // namespace flip::launch
