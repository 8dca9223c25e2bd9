// The announcement gate's bookkeeping and the SPDP datagram hash.
#include "announcement_gate.hpp"

#include <algorithm>

#include "flip/common/fnv1a.hpp"
#include "rtps_wire.hpp"

namespace flip::transport::detail {

void AnnouncementGate::announcementFrom(uint32_t index, uint32_t incarnation) {
  auto [it, inserted] = peers_.try_emplace(index);
  Peer& peer = it->second;
  if (inserted || peer.incarnation != incarnation) {
    peer.contested = peer.contested || !inserted;
    peer.incarnation = incarnation;
    peer.knows_us = false;
    ++peer.generation;
  }
}

void AnnouncementGate::knownBy(uint32_t index, uint32_t incarnation) {
  auto [it, inserted] = peers_.try_emplace(index);
  Peer& peer = it->second;
  if (!inserted && peer.incarnation != incarnation) {
    peer.contested = true;
    ++peer.generation;
  }
  peer.incarnation = incarnation;
  // Two incarnations for one index (a restart, or one claiming another's index): which one the
  // port reaches is unknown, so the peer is never taken to know us.
  peer.knows_us = !peer.contested;
}

bool AnnouncementGate::allow(uint64_t destination, std::optional<uint32_t> peer_index,
                             uint64_t content_hash, Clock::time_point now) {
  Peer peer;
  if (peer_index) {
    if (auto it = peers_.find(*peer_index); it != peers_.end()) {
      peer = it->second;
    }
  }
  auto [it, first] = sent_.try_emplace(destination);
  Sent& last = it->second;
  const bool fresh =
      first || last.content_hash != content_hash || last.peer_generation != peer.generation;
  if (fresh) last.unanswered = 0;
  Clock::duration interval = min_interval_;
  if (!peer.knows_us) {
    // Exponential back-off while unanswered: min_interval / 6, / 3, / 1.5, then min_interval.
    const uint32_t doublings = last.unanswered == 0 ? 0 : std::min(last.unanswered - 1, 3u);
    interval = std::min(min_interval_, (min_interval_ / 6) * (1 << doublings));
  }
  if (!fresh && now - last.at < interval) {
    ++suppressed_;
    return false;
  }
  last = Sent{content_hash, peer.generation, now, peer.knows_us ? 0 : last.unanswered + 1};
  ++passed_;
  return true;
}

std::optional<uint64_t> spdpAnnouncementHash(const uint8_t* data, uint32_t size) {
  uint64_t hash = kFnv1aOffset;
  bool any_data = false;
  bool only_announcements = true;
  const bool whole = forEachSubmessage(data, size, [&](const WireSubmessage& m) {
    if (m.id == rtps_id::kData && isEntity(m.writerId(), kSpdpWriter)) {
      hash = fnv1a(hash, m.body, m.body_size);
      any_data = true;
      return true;
    }
    if (isDecoration(m.id)) {
      return true;  // the timestamp changes with every copy
    }
    only_announcements = false;
    return false;
  });
  if (!whole || !only_announcements || !any_data) {
    return std::nullopt;
  }
  return hash;
}

}  // namespace flip::transport::detail
