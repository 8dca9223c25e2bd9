// FLIP GUID prefixes: encoding the run index and incarnation, and reading them back from the
// RTPS header of a datagram.
#include "flip/protocol/sender_id.hpp"

#include <cstring>

namespace flip::protocol {
namespace {

constexpr uint8_t kMagic[4] = {'F', 'L', 'I', 'P'};
constexpr uint8_t kRtps[4] = {'R', 'T', 'P', 'S'};
constexpr size_t kRtpsHeaderSize = 20;  // "RTPS", version (2), vendor (2), GUID prefix (12)
constexpr size_t kPrefixOffset = 8;

void putBigEndian(uint32_t value, uint8_t* out) {
  out[0] = static_cast<uint8_t>(value >> 24);
  out[1] = static_cast<uint8_t>(value >> 16);
  out[2] = static_cast<uint8_t>(value >> 8);
  out[3] = static_cast<uint8_t>(value);
}

uint32_t getBigEndian(const uint8_t* in) {
  return (uint32_t{in[0]} << 24) | (uint32_t{in[1]} << 16) | (uint32_t{in[2]} << 8) |
         uint32_t{in[3]};
}

}  // namespace

GuidPrefix makeGuidPrefix(uint32_t index, uint32_t incarnation) {
  GuidPrefix prefix{};
  std::memcpy(prefix.data(), kMagic, 4);
  putBigEndian(index, prefix.data() + 4);
  putBigEndian(incarnation, prefix.data() + 8);
  return prefix;
}

std::optional<SenderId> parseGuidPrefix(const uint8_t* prefix) {
  if (std::memcmp(prefix, kMagic, 4) != 0) {
    return std::nullopt;
  }
  return SenderId{getBigEndian(prefix + 4), getBigEndian(prefix + 8)};
}

std::optional<SenderId> datagramSender(const uint8_t* data, size_t size) {
  if (data == nullptr || size < kRtpsHeaderSize || std::memcmp(data, kRtps, 4) != 0) {
    return std::nullopt;
  }
  return parseGuidPrefix(data + kPrefixOffset);
}

IdentityTag identityTagFromSubjectDigest(const std::array<uint8_t, kSubjectDigestSize>& digest) {
  IdentityTag tag{};
  tag[0] = static_cast<uint8_t>(0x80 | (digest[0] >> 1));
  for (size_t i = 1; i < tag.size(); ++i) {
    tag[i] = static_cast<uint8_t>((digest[i - 1] << 7) | (digest[i] >> 1));
  }
  return tag;
}

bool isAuthenticatedPrefix(const uint8_t* prefix) { return (prefix[0] & 0x80) != 0; }

void SenderDirectory::addIdentity(const IdentityTag& tag, uint32_t index) {
  identities_[tag] = index;
}

std::optional<SenderId> SenderDirectory::resolve(const uint8_t* prefix) const {
  if (!secured()) {
    return parseGuidPrefix(prefix);
  }
  IdentityTag tag{};
  std::memcpy(tag.data(), prefix, tag.size());
  const auto it = identities_.find(tag);
  if (it == identities_.end()) {
    return std::nullopt;
  }
  return SenderId{it->second, getBigEndian(prefix + tag.size())};
}

std::optional<SenderId> SenderDirectory::datagramSender(const uint8_t* data, size_t size) const {
  if (data == nullptr || size < kRtpsHeaderSize || std::memcmp(data, kRtps, 4) != 0) {
    return std::nullopt;
  }
  return resolve(data + kPrefixOffset);
}

}  // namespace flip::protocol
