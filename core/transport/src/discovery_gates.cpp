// The gates' classification, per-destination decision and arrival bookkeeping.
#include "discovery_gates.hpp"

#include <algorithm>

#include "rtps_wire.hpp"

namespace flip::transport::detail {

DiscoveryGates::DiscoveryGates(const DiscoveryGateParams& params) : params_(params) {
  if (!params_.senders) {
    params_.senders = std::make_shared<protocol::SenderDirectory>();
  }
  if (params_.announcement_min_interval.count() > 0) {
    announcements_.emplace(params_.announcement_min_interval, params_.announcement_data_refresh);
  }
  if (params_.heartbeat_refresh.count() > 0) {
    // One heartbeat still goes after the first ACKNACK: it ends a reader's preemptive ACKNACKs.
    heartbeats_.emplace(params_.heartbeat_refresh, 1);
  }
}

std::optional<DiscoveryGates::Outgoing> DiscoveryGates::classify(const uint8_t* data,
                                                                 uint32_t size) const {
  Outgoing d;
  if (announcements_) {
    d.announcement = spdpAnnouncementHash(data, size);
    if (d.announcement) {
      return d;
    }
  }
  if (heartbeats_) {
    d.heartbeats = sedpHeartbeats(data, size);
    if (!d.heartbeats.empty()) {
      return d;
    }
  }
  return std::nullopt;
}

std::optional<uint32_t> DiscoveryGates::peerOf(uint32_t ipv4, uint32_t port) const {
  if (!params_.peer_of_destination) return std::nullopt;
  const auto found = params_.peer_of_destination->find(destinationKey(ipv4, port));
  if (found == params_.peer_of_destination->end()) return std::nullopt;
  return found->second;
}

bool DiscoveryGates::allow(const Outgoing& datagram, uint32_t ipv4, uint32_t port,
                           Clock::time_point now) {
  const std::optional<uint32_t> peer = peerOf(ipv4, port);
  std::lock_guard<std::mutex> lock(mutex_);
  if (datagram.announcement) {
    const uint64_t destination = destinationKey(ipv4, port);
    return !announcements_ || announcements_->allow(destination, peer, *datagram.announcement, now);
  }
  if (!peer || !heartbeats_) {
    return true;
  }
  bool needed = false;  // the datagram goes if any of its heartbeats is news to the peer
  for (const auto& [writer, last] : datagram.heartbeats) {
    needed = heartbeats_->allow(*peer, writer, last, now) || needed;
  }
  return needed;
}

void DiscoveryGates::sentTo(const std::vector<std::pair<uint32_t, uint32_t>>& destinations,
                            Clock::time_point now) {
  if (!tracksData()) return;  // it implies the announcement gate
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [ipv4, port] : destinations) {
    if (const std::optional<uint32_t> peer = peerOf(ipv4, port)) {
      announcements_->dataTo(*peer, now);
    }
  }
}

namespace {

// What an arriving datagram says besides an announcement, in one pass over its submessages.
struct ArrivalScan {
  // DATA or DATA_FRAG of a user-defined writer (entity kinds with the two top bits clear;
  // builtin ones are 0xc0 and up, vendor-specific 0x40 and up).
  bool user_data = false;
  bool addressed_to_own = false;  // an INFO_DST naming `own`
};

ArrivalScan scanArrival(const uint8_t* data, uint32_t size, const protocol::GuidPrefix& own) {
  ArrivalScan scan;
  forEachSubmessage(data, size, [&](const WireSubmessage& m) {
    if (m.id == rtps_id::kInfoDestination) {
      scan.addressed_to_own = scan.addressed_to_own || (m.body_size >= own.size() &&
                                                        std::equal(own.begin(), own.end(), m.body));
    } else if (m.id == rtps_id::kData || m.id == rtps_id::kDataFrag) {
      const uint8_t* writer = m.writerId();
      scan.user_data = scan.user_data || (writer != nullptr && (writer[3] & 0xc0) == 0);
    }
    return !(scan.user_data && scan.addressed_to_own);
  });
  return scan;
}

}  // namespace

void DiscoveryGates::setOwnPrefix(const protocol::GuidPrefix& prefix) {
  std::lock_guard<std::mutex> lock(mutex_);
  params_.own_prefix = prefix;
}

void DiscoveryGates::onArrival(const uint8_t* data, uint32_t size, uint32_t index,
                               uint32_t incarnation, Clock::time_point now) {
  const bool announcement = spdpAnnouncementHash(data, size).has_value();
  protocol::GuidPrefix own;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    own = params_.own_prefix;
  }
  const bool own_known = std::any_of(own.begin(), own.end(), [](uint8_t b) { return b != 0; });
  const ArrivalScan scan = announcement ? ArrivalScan{} : scanArrival(data, size, own);
  // Traffic for someone else (a predecessor on our ports) says nothing of what it has of ours.
  const bool for_us = announcement || !own_known || scan.addressed_to_own;
  std::vector<std::pair<uint32_t, int64_t>> acks;
  if (!announcement && for_us && heartbeats_) {
    acks = sedpAckNacks(data, size);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (scan.user_data && tracksData()) {
    announcements_->dataFrom(index, incarnation, now);
  }
  if (!for_us) {
    return;
  }
  for (const auto& [writer, base] : acks) {
    heartbeats_->onAckNack(index, incarnation, writer, base);
  }
  if (!announcements_) {
    return;
  }
  if (announcement) {
    announcements_->announcementFrom(index, incarnation);
  } else {
    announcements_->knownBy(index, incarnation);  // endpoint discovery or data: it has ours
  }
}

uint64_t DiscoveryGates::announcementsSuppressed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return announcements_ ? announcements_->suppressed() : 0;
}

uint64_t DiscoveryGates::heartbeatsSuppressed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return heartbeats_ ? heartbeats_->suppressed() : 0;
}

}  // namespace flip::transport::detail
