// OctoMap binary (.bt) files and byte strings: loading, saving, and the bytes carried by the DDS
// map message. Only occupancy survives (the binary format stores max-likelihood free/occupied
// bits).
#pragma once

#include <octomap/OcTree.h>

#include <cstddef>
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

// A tree of more nodes than this is refused before any is allocated (about 24 bytes each, so
// 400 MB; a forest map of 100 agents has 60 thousand). The binary format spends 2 bytes per inner
// node, so a 64 MiB message could otherwise describe 270 million nodes, several GB.
inline constexpr std::size_t kMaxOctreeNodes = std::size_t{16} << 20;

// The number of nodes (inner and leaves, the root included) the binary body of an OcTree
// describes, counted without building it: the 2-byte child records from `data` on. Errors for a
// missing `data` line, a truncated body, or more than max_nodes nodes.
Result<std::size_t> countOctreeNodes(std::string_view bytes, std::size_t max_nodes);

// Parses bytes made by serializeOctree; `source` names them in errors (e.g. "map message"). A
// tree of more than max_nodes nodes is refused before it is built.
Result<std::shared_ptr<octomap::OcTree>> deserializeOctree(std::string_view bytes,
                                                           std::string_view source,
                                                           std::size_t max_nodes = kMaxOctreeNodes);

}  // namespace flip::world
