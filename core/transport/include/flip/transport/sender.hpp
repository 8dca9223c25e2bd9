// Who sent a datagram or a sample: FLIP participants carry their run index in an explicit RTPS
// GUID prefix ("FLIP", index, incarnation), and the run's index layout (agents first, then others).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace flip::transport {

using GuidPrefix = std::array<uint8_t, 12>;

// Prefix layout: bytes 0..3 "FLIP"; 4..7 the participant index (big endian), so Fast DDS sees each
// participant as its own process and never short-cuts the transport; 8..11 an incarnation nonce,
// so that a restarted process is a new DDS participant with fresh sequence numbers.
struct SenderId {
  uint32_t index = 0;        // participant index within the run
  uint32_t incarnation = 0;  // differs between runs of the same index
};

GuidPrefix makeGuidPrefix(uint32_t index, uint32_t incarnation);

// The sender encoded in a 12-byte GUID prefix, or nullopt if it is not a FLIP prefix.
std::optional<SenderId> parseGuidPrefix(const uint8_t* prefix);

// The sender of an RTPS datagram (header bytes 8..19 are the sender's GUID prefix); nullopt when
// the datagram is shorter than an RTPS header, is not RTPS, or comes from a foreign participant.
std::optional<SenderId> datagramSender(const uint8_t* data, size_t size);

// Participant indices of one run: agents own 0..agent_count-1 (so an agent's index is its id),
// then the world, the recorder and any tools. The launcher assigns them.
struct RunLayout {
  uint32_t agent_count = 0;
  uint32_t tool_count = 1;  // extra participants (hostile publisher, probes, a ROS 2 observer)

  uint32_t agentIndex(uint32_t agent_id) const { return agent_id; }
  uint32_t worldIndex() const { return agent_count; }
  uint32_t recorderIndex() const { return agent_count + 1; }
  uint32_t toolIndex(uint32_t k) const { return agent_count + 2 + k; }
  uint32_t participantCount() const { return agent_count + 2 + tool_count; }
};

}  // namespace flip::transport
