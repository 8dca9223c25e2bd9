// Dotted IPv4 addresses as the scenario, the hosts file and the transport read them.
#pragma once

#include <arpa/inet.h>

#include <cstdint>
#include <optional>
#include <string>

namespace flip {

// The address as a big-endian integer (10.0.0.2 -> 0x0A000002), or nothing when `text` is not a
// dotted IPv4 address.
inline std::optional<uint32_t> parseIpv4(const std::string& text) {
  in_addr parsed{};
  if (inet_pton(AF_INET, text.c_str(), &parsed) != 1) return std::nullopt;
  return ntohl(parsed.s_addr);
}

inline bool isIpv4(const std::string& text) { return parseIpv4(text).has_value(); }

}  // namespace flip
