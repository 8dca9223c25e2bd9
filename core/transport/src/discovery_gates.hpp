// The two discovery gates as one component: which outgoing datagrams they act on, which copies of
// those a peer still needs, and what arriving traffic tells them (a peer's announcement, its
// ACKNACKs, its endpoint traffic). Pure: bytes, ports and times in, decisions out; thread-safe.
// GatedTransport (gated_transport.hpp) is the transport layer around it (docs/dds.md).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "announcement_gate.hpp"
#include "flip/protocol/sender_id.hpp"
#include "heartbeat_gate.hpp"

namespace flip::transport::detail {

// A UDP destination as one number: the IPv4 address as a big-endian integer, then the port.
inline uint64_t destinationKey(uint32_t ipv4, uint32_t port) {
  return (uint64_t{ipv4} << 32) | port;
}

struct DiscoveryGateParams {
  // Announcement gate (AnnouncementGate's min_interval); zero = off.
  std::chrono::milliseconds announcement_min_interval{0};
  // The announcement gate's data_refresh; zero = off.
  std::chrono::milliseconds announcement_data_refresh{0};
  // Heartbeat gate (HeartbeatGate's refresh); zero = off.
  std::chrono::milliseconds heartbeat_refresh{0};
  // Who a destination is: destinationKey(ipv4, metatraffic or user unicast port) -> participant
  // index, for every participant of the run on every host. A destination outside it is no run
  // participant (and nothing maps to one when it is null).
  std::shared_ptr<const std::unordered_map<uint64_t, uint32_t>> peer_of_destination;
  // Who sent an arriving datagram; null = FLIP prefixes only (a plain run).
  std::shared_ptr<const protocol::SenderDirectory> senders;
  // This participant's GUID prefix (all zero: not known). Once known, only traffic addressed to
  // it (an INFO_DST naming it) tells the gates what a peer has of ours: a peer still talking to
  // a dead predecessor on our ports (a restarted process inherits its index and ports, and the
  // peer keeps the old proxy for its lease) knows nothing of us, and its ACKNACKs count that
  // predecessor's sequence numbers.
  protocol::GuidPrefix own_prefix{};

  bool any() const {
    return announcement_min_interval.count() > 0 || heartbeat_refresh.count() > 0;
  }
};

class DiscoveryGates {
 public:
  using Clock = std::chrono::steady_clock;

  explicit DiscoveryGates(const DiscoveryGateParams& params);

  // What an outgoing datagram is to the gates that are on: an SPDP announcement (its hash) or
  // SEDP heartbeats only (writer, last sequence number each).
  struct Outgoing {
    std::optional<uint64_t> announcement;
    std::vector<std::pair<uint32_t, int64_t>> heartbeats;
  };
  // nullopt for anything the gates leave alone (user data included).
  std::optional<Outgoing> classify(const uint8_t* data, uint32_t size) const;

  // May the copy of `datagram` to `ipv4` (network byte order as read) and `port` go? Records the
  // copies that go. Heartbeats to a port outside the run's layout always go.
  bool allow(const Outgoing& datagram, uint32_t ipv4, uint32_t port, Clock::time_point now);

  // Does the announcement gate want to hear of sends other than announcements (sentTo)?
  bool tracksData() const {
    return params_.announcement_min_interval.count() > 0 &&
           params_.announcement_data_refresh.count() > 0;
  }
  // A datagram that is no announcement went to these (ipv4, port) destinations.
  void sentTo(const std::vector<std::pair<uint32_t, uint32_t>>& destinations,
              Clock::time_point now);

  // The run participant that sent an arriving datagram, if it is one.
  std::optional<protocol::SenderId> senderOf(const uint8_t* data, uint32_t size) const {
    return params_.senders->datagramSender(data, size);
  }
  // A datagram from run participant (index, incarnation) reached Fast DDS.
  void onArrival(const uint8_t* data, uint32_t size, uint32_t index, uint32_t incarnation,
                 Clock::time_point now);
  // The prefix Fast DDS gave the participant (a secured one differs from the one asked for).
  void setOwnPrefix(const protocol::GuidPrefix& prefix);

  uint64_t announcementsSuppressed() const;
  uint64_t heartbeatsSuppressed() const;

 private:
  std::optional<uint32_t> peerOf(uint32_t ipv4, uint32_t port) const;

  DiscoveryGateParams params_;
  mutable std::mutex mutex_;
  std::optional<AnnouncementGate> announcements_;  // off when its interval is 0
  std::optional<HeartbeatGate> heartbeats_;        // off when its refresh is 0
};

}  // namespace flip::transport::detail
