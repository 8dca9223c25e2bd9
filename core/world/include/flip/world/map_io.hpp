// OctoMap binary (.bt) files and byte strings: loading, saving, and the bytes carried by the DDS
// map message. Only occupancy survives (the binary format stores max-likelihood free/occupied
// bits).
#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <string_view>

#include "flip/common/result.hpp"

namespace flip::world {

// Reads an OctoMap binary OcTree file (.bt, as written by octomap's writeBinary). Errors name the
// path: missing or unreadable file, empty file, not an OcTree binary, or a corrupt body.
Result<std::shared_ptr<octomap::OcTree>> loadOctree(const std::string& path);

// Writes `tree` as a .bt file (the tree itself is not modified).
Status saveOctree(const octomap::OcTree& tree, const std::string& path);

// The .bt bytes of `tree`, for a message payload.
std::string serializeOctree(const octomap::OcTree& tree);

// Parses bytes made by serializeOctree; `source` names them in errors (e.g. "map message").
Result<std::shared_ptr<octomap::OcTree>> deserializeOctree(std::string_view bytes,
                                                           std::string_view source);

}  // namespace flip::world
