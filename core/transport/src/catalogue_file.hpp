// The static endpoint catalogue as a file every process of a run (and later runs) can share.
//
// Fast DDS copies a "data://" catalogue into each of its copies of the participant attributes
// (half a megabyte each at 120 agents: 2.9 MiB more RSS per agent, docs/dds.md); a "file://" URI
// costs a path. The file is named by a hash of its content, so a run never reads another run's
// catalogue, and written atomically (a temporary name, then rename) into a directory only this
// user can write, so nobody else can plant or swap it.
#pragma once

#include <filesystem>
#include <string>

#include "flip/common/result.hpp"

namespace flip::transport::detail {

// `parent`/flip-<euid>: created with mode 0700, or reused only when it is a directory (not a
// symlink) owned by this user and closed to others.
Result<std::filesystem::path> privateDirectory(const std::filesystem::path& parent);

// The path of `parent`/flip-<euid>/flip-static-edp-<hash>.xml holding exactly `xml`: reused when
// it already does, (re)written otherwise. Errors name the file or the directory.
Result<std::string> sharedCatalogueFile(const std::string& xml,
                                        const std::filesystem::path& parent);

}  // namespace flip::transport::detail
