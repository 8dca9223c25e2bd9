// The running program's own path (/proc/self/exe): the tools find the binaries built beside them.
#pragma once

#include <filesystem>
#include <system_error>

namespace flip {

// The executable's absolute path, or an empty path when /proc does not tell.
inline std::filesystem::path ownExecutable() {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : self;
}

}  // namespace flip
