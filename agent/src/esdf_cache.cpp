// The per-host distance field cache: flock for the build, rename for the file, mmap for readers.
#include "flip/agent/esdf_cache.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string_view>
#include <utility>

#include "flip/agent/obstacle_field.hpp"
#include "flip/common/fnv1a.hpp"

namespace flip::agent {
namespace {

// Closes a descriptor when it goes out of scope (and releases its flock with it).
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// A read-only shared mapping of a whole file, unmapped when the last holder lets go.
std::shared_ptr<const void> mapFile(int fd, std::size_t size) {
  void* at = mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
  if (at == MAP_FAILED) return nullptr;
  return std::shared_ptr<const void>(at,
                                     [size](const void* p) { munmap(const_cast<void*>(p), size); });
}

// The cached field at `path`, or nothing when the file is absent or not a valid field.
std::unique_ptr<world::EsdfMap> readCached(const std::filesystem::path& path) {
  const Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  struct stat st {};
  // Only a file of this user: /dev/shm is every user's, and a field decides where agents fly.
  if (fd.get() < 0 || fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0 ||
      st.st_uid != geteuid()) {
    return nullptr;
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  std::shared_ptr<const void> mapped = mapFile(fd.get(), size);
  if (!mapped) return nullptr;
  const auto* bytes = static_cast<const uint8_t*>(mapped.get());
  auto field = world::EsdfMap::fromBytes(bytes, size, mapped);
  return field ? std::move(*field) : nullptr;
}

// Writes the field to a temporary name beside `path` and renames it into place.
bool writeCached(const world::EsdfMap& field, const std::filesystem::path& path) {
  const std::vector<uint8_t> bytes = field.toBytes();
  const std::string tmp = path.string() + ".tmp." + std::to_string(getpid());
  const Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644));
  if (fd.get() < 0) return false;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      ::unlink(tmp.c_str());
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace

std::filesystem::path defaultEsdfCacheDir() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec) && access("/dev/shm", W_OK) == 0) {
    return "/dev/shm";
  }
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  return ec ? std::filesystem::path("/tmp") : tmp;
}

std::string esdfCacheName(const protocol::ObstacleMap& map) {
  const world::EsdfParams p = esdfParamsFor(map);
  uint64_t h = fnv1a(kFnv1aOffset, map.octomap_binary.data(), map.octomap_binary.size());
  const double grid[] = {p.bounds.min.x(), p.bounds.min.y(), p.bounds.min.z(),
                         p.bounds.max.x(), p.bounds.max.y(), p.bounds.max.z(),
                         p.resolution_m,   p.floor_z_m,      p.ceiling_z_m};
  h = fnv1a(h, grid, sizeof grid);
  const uint8_t planes[] = {p.floor_enabled, p.ceiling_enabled};
  h = fnv1a(h, planes, sizeof planes);
  char name[40];
  std::snprintf(name, sizeof name, "flip-esdf-%016llx", static_cast<unsigned long long>(h));
  return name;
}

Result<CachedField> cachedObstacleField(const protocol::ObstacleMap& map,
                                        const std::filesystem::path& dir) {
  const std::string name = esdfCacheName(map);
  const std::filesystem::path file = dir / (name + ".bin");
  const Fd lock(
      ::open((dir / (name + ".lock")).c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644));
  // Whoever holds the lock is building: wait for it, then read its file.
  if (lock.get() >= 0 && flock(lock.get(), LOCK_EX) == 0) {
    if (auto cached = readCached(file)) return CachedField{std::move(cached), false};
  }
  Result<CachedField> built = ownObstacleField(map);
  if (!built) return built;
  if (lock.get() >= 0 && writeCached(*built->field, file)) {
    // Serve this process from the shared file too, so its pages are the host's one copy, and
    // give the build's heap back: kept, it made the builder the run's largest agent (50.2 MiB
    // against 42.3 at most for the others in a 240-agent run).
    if (auto cached = readCached(file)) {
      built->field.reset();
      malloc_trim(0);
      return CachedField{std::move(cached), true};
    }
  }
  return built;
}

Result<CachedField> ownObstacleField(const protocol::ObstacleMap& map) {
  auto built = buildObstacleField(map);
  if (!built) return built.error();
  return CachedField{std::move(*built), true};
}

}  // namespace flip::agent
