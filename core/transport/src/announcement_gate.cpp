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
    peer.data_from.reset();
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

void AnnouncementGate::dataFrom(uint32_t index, uint32_t incarnation, Clock::time_point now) {
  const auto it = peers_.find(index);
  // Only from the incarnation whose announcement we heard: we know whom it came from.
  if (it != peers_.end() && it->second.incarnation == incarnation && !it->second.contested) {
    it->second.data_from = now;
  }
}

void AnnouncementGate::dataTo(uint32_t index, Clock::time_point now) { data_to_[index] = now; }

bool AnnouncementGate::dataBothWays(uint32_t index, const Peer& peer, Clock::time_point now) const {
  const Clock::duration window = data_refresh_ / 2;
  const auto to = data_to_.find(index);
  return !peer.contested && peer.data_from && now - *peer.data_from <= window &&
         to != data_to_.end() && now - to->second <= window;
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
    // Exponential back-off while unanswered: min_interval / 15 after the first copy (a peer
    // just up may have dropped it), then / 6, / 3, / 1.5, then min_interval.
    if (last.unanswered <= 1) {
      interval = min_interval_ / 15;
    } else {
      const uint32_t doublings = std::min(last.unanswered - 2, 3u);
      interval = std::min(min_interval_, (min_interval_ / 6) * (1 << doublings));
    }
  }
  if (!fresh && data_refresh_.count() > 0 && peer_index && now - last.since >= data_refresh_ &&
      dataBothWays(*peer_index, peer, now)) {
    interval = std::max(interval, data_refresh_);
  }
  if (!fresh && now - last.at < interval) {
    ++suppressed_;
    return false;
  }
  last = Sent{content_hash, peer.generation, now, fresh ? now : last.since,
              peer.knows_us ? 0 : last.unanswered + 1};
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
