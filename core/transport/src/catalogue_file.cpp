// Writes or reuses the shared static endpoint catalogue file.
#include "catalogue_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "flip/common/fnv1a.hpp"

namespace flip::transport::detail {
namespace {

bool holds(const std::filesystem::path& path, const std::string& xml) {
  std::error_code error;
  if (std::filesystem::file_size(path, error) != xml.size() || error) {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::string existing(xml.size(), '\0');
  return in.read(existing.data(), static_cast<std::streamsize>(existing.size())) && existing == xml;
}

}  // namespace

Result<std::filesystem::path> privateDirectory(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / ("flip-" + std::to_string(geteuid()));
  if (mkdir(path.c_str(), 0700) != 0 && errno != EEXIST) {
    return Error{"endpoint_discovery: cannot create " + path.string() + ": " +
                 std::strerror(errno)};
  }
  struct stat st {};
  if (lstat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != geteuid() ||
      (st.st_mode & 077) != 0) {
    // Planted by someone else (a symlink, another owner, open to others): never written into.
    return Error{"endpoint_discovery: " + path.string() +
                 " is not a private directory of this user (mode 0700); remove it"};
  }
  return path;
}

Result<std::string> sharedCatalogueFile(const std::string& xml,
                                        const std::filesystem::path& parent) {
  const Result<std::filesystem::path> own = privateDirectory(parent);
  if (!own) return own.error();
  const std::filesystem::path& dir = *own;
  const uint64_t hash = fnv1a(kFnv1aOffset, xml.data(), xml.size());
  char name[64];
  std::snprintf(name, sizeof(name), "flip-static-edp-%016llx.xml",
                static_cast<unsigned long long>(hash));
  const std::filesystem::path path = dir / name;
  if (holds(path, xml)) {
    return path.string();  // another process of the run (or an earlier run) wrote it
  }
  const std::filesystem::path temporary =
      dir / (std::string(name) + "." + std::to_string(getpid()) + ".tmp");
  {
    const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0600);
    std::size_t written = 0;
    while (fd >= 0 && written < xml.size()) {
      const ssize_t n = write(fd, xml.data() + written, xml.size() - written);
      if (n <= 0) break;
      written += static_cast<std::size_t>(n);
    }
    if (fd >= 0) close(fd);
    if (written != xml.size()) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return Error{"endpoint_discovery: could not write the static catalogue " +
                   temporary.string()};
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    return Error{"endpoint_discovery: could not write the static catalogue " + path.string()};
  }
  return path.string();
}

}  // namespace flip::transport::detail
