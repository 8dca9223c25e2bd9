// Writes or reuses the shared static endpoint catalogue file.
#include "catalogue_file.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>

#include "fnv1a.hpp"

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

Result<std::string> sharedCatalogueFile(const std::string& xml, const std::filesystem::path& dir) {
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
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << xml;
    if (!out.flush()) {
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
