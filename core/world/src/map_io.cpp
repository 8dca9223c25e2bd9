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

Result<std::shared_ptr<octomap::OcTree>> deserializeOctree(std::string_view bytes,
                                                           std::string_view source) {
  if (bytes.empty()) return sourceError(source, "empty OctoMap data");
  // octomap accepts a legacy header too, but reports failures only on stderr: check ours first so
  // the common mistake (a .ot file, a text file) gets a clear message.
  if (bytes.substr(0, kBinaryHeader.size()) != kBinaryHeader) {
    return sourceError(
        source,
        "not an OctoMap binary OcTree (.bt): missing '# Octomap OcTree binary file' header");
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
