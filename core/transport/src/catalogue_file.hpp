// The static endpoint catalogue as a file every process of a run (and later runs) can share.
//
// Fast DDS copies a "data://" catalogue into each of its copies of the participant attributes
// (half a megabyte each at 120 agents: 2.9 MiB more RSS per agent, docs/dds.md); a "file://" URI
// costs a path. The file is named by a hash of its content, so a run never reads another run's
// catalogue, and written atomically (a temporary name, then rename).
#pragma once

#include <filesystem>
#include <string>

#include "flip/common/result.hpp"

namespace flip::transport::detail {

// The path of `dir`/flip-static-edp-<hash>.xml holding exactly `xml`: reused when it already
// does, (re)written otherwise. Errors name the file.
Result<std::string> sharedCatalogueFile(const std::string& xml, const std::filesystem::path& dir);

}  // namespace flip::transport::detail
