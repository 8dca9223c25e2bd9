// OctoMap .bt files and byte strings through octomap's binary stream reader and writer.
#include "flip/world/map_io.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

namespace flip::world {
namespace {

constexpr std::string_view kBinaryHeader = "# Octomap OcTree binary file";

Error sourceError(std::string_view source, std::string_view reason) {
  return Error{std::string(source) + ": " + std::string(reason)};
}

}  // namespace

Result<std::size_t> countOctreeNodes(std::string_view bytes, std::size_t max_nodes) {
  // The header ends with a line "data"; the body follows it.
  std::size_t pos = 0;
  bool empty_tree = false;  // "size 0": an empty tree has no body
  for (;;) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) return Error{"no 'data' line in the OctoMap header"};
    std::string_view line = bytes.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = eol + 1;
    if (line == "size 0") empty_tree = true;
    if (line == "data") break;
  }
  if (empty_tree) return std::size_t{0};
  // Depth first, every inner node is one record of 8 two-bit child codes (0 none, 1 free leaf,
  // 2 occupied leaf, 3 inner); each inner child's record comes later in the stream, so counting
  // the records still owed is enough.
  std::size_t nodes = 1;
  std::size_t owed = 1;
  while (owed > 0) {
    if (bytes.size() - pos < 2) return Error{"truncated OctoMap body"};
    const auto low = static_cast<unsigned char>(bytes[pos]);
    const auto high = static_cast<unsigned char>(bytes[pos + 1]);
    pos += 2;
    --owed;
    for (unsigned codes : {static_cast<unsigned>(low), static_cast<unsigned>(high)}) {
      for (int i = 0; i < 4; ++i) {
        const unsigned code = (codes >> (2 * i)) & 3u;
        if (code != 0) ++nodes;
        if (code == 3) ++owed;
      }
    }
    if (nodes > max_nodes) {
      return Error{"the tree has more than " + std::to_string(max_nodes) + " nodes"};
    }
  }
  return nodes;
}

Result<std::shared_ptr<octomap::OcTree>> deserializeOctree(std::string_view bytes,
                                                           std::string_view source,
                                                           std::size_t max_nodes) {
  if (bytes.empty()) return sourceError(source, "empty OctoMap data");
  // octomap accepts a legacy header too, but reports failures only on stderr: check ours first so
  // the common mistake (a .ot file, a text file) gets a clear message.
  if (bytes.substr(0, kBinaryHeader.size()) != kBinaryHeader) {
    return sourceError(
        source,
        "not an OctoMap binary OcTree (.bt): missing '# Octomap OcTree binary file' header");
  }
  if (auto counted = countOctreeNodes(bytes, max_nodes); !counted) {
    return sourceError(source, counted.error().message);
  }
  std::istringstream in(std::string(bytes), std::ios::in | std::ios::binary);
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  if (!tree->readBinary(in)) {
    return sourceError(source,
                       "corrupt or truncated OctoMap binary data (wrong tree id, size or body)");
  }
  if (!std::isfinite(tree->getResolution()) || tree->getResolution() <= 0.0) {
    return sourceError(source, "OctoMap resolution is not a positive number");
  }
  return tree;
}

Result<std::shared_ptr<octomap::OcTree>> loadOctree(const std::string& path) {
  std::ifstream file(path, std::ios::in | std::ios::binary);
  if (!file) return sourceError(path, "cannot open file");
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) return sourceError(path, "read error");
  return deserializeOctree(bytes, path);
}

std::string serializeOctree(const octomap::OcTree& tree) {
  std::ostringstream out(std::ios::out | std::ios::binary);
  tree.writeBinaryConst(out);
  return std::move(out).str();
}

Status saveOctree(const octomap::OcTree& tree, const std::string& path) {
  std::ofstream file(path, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!file) return sourceError(path, "cannot open file for writing");
  const std::string bytes = serializeOctree(tree);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.close();
  if (!file) return sourceError(path, "write error");
  return Status::success();
}

}  // namespace flip::world
