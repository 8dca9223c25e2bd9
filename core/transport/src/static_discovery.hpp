// The endpoint catalogue of Fast DDS's STATIC endpoint discovery for a FLIP run.
//
// With static EDP a participant learns a peer's endpoints from an XML catalogue instead of SEDP:
// the peer's announcement (SPDP) lists the user ids of the endpoints it has, and the catalogue
// says, per participant name and user id, the topic, type and QoS of each. A FLIP run is
// described by its participant count alone: participant i is named staticParticipantName(i) and
// gives its endpoint of slot s the user id staticUserId(i, s) (Fast DDS wants user ids unique
// across the whole catalogue). Every participant may have every endpoint; only the ones a peer
// announces are matched. Pure: no Fast DDS types.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace flip::transport::detail {

// Endpoint slots per participant: a writer and a reader for each of the run's six topics.
inline constexpr uint16_t kStaticEndpointSlots = 12;
// Participants a catalogue can describe (user ids are positive 16-bit numbers).
inline constexpr uint32_t kStaticMaxParticipants = 32767 / kStaticEndpointSlots;

// The endpoint slot of a topic's writer (2 n) or reader (2 n + 1); n is TopicTraits::kTopicSlot.
constexpr uint16_t endpointSlot(uint16_t topic_slot, bool writer) {
  return static_cast<uint16_t>(2 * topic_slot + (writer ? 0 : 1));
}

enum class StaticDurability : uint8_t { kVolatile, kTransientLocal };

struct StaticEndpoint {
  uint16_t slot = 0;  // below kStaticEndpointSlots, unique per endpoint
  bool writer = true;
  std::string topic;
  std::string type;
  bool keyed = false;
  bool reliable = false;
  StaticDurability durability = StaticDurability::kVolatile;
};

std::string staticParticipantName(uint32_t participant_index);
int16_t staticUserId(uint32_t participant_index, uint16_t slot);

// The catalogue of participants 0..participant_count-1, each with every endpoint of `endpoints`.
// Throws std::invalid_argument on a slot out of range, a repeated slot, or too many participants.
std::string staticDiscoveryXml(const std::vector<StaticEndpoint>& endpoints,
                               uint32_t participant_count);

}  // namespace flip::transport::detail
