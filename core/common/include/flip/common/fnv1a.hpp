// FNV-1a, 64 bits: the hash for the transport's writer keys, SPDP contents and catalogue file
// names and for the agents' distance field cache names (fast and stable across processes and
// runs; not for anything an attacker must not collide).
#pragma once

#include <cstddef>
#include <cstdint>

namespace flip {

inline constexpr uint64_t kFnv1aOffset = 0xCBF29CE484222325ull;

// Continues `hash` over `size` bytes (start from kFnv1aOffset).
inline uint64_t fnv1a(uint64_t hash, const void* data, size_t size) {
  const auto* bytes = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) {
    hash = (hash ^ bytes[i]) * 0x100000001B3ull;
  }
  return hash;
}

}  // namespace flip
