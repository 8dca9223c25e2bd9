// The heartbeat gate's bookkeeping and the SEDP heartbeat and ACKNACK readers.
#include "heartbeat_gate.hpp"

#include "rtps_wire.hpp"

namespace flip::transport::detail {
namespace {

std::optional<uint32_t> sedpWriter(const WireSubmessage& m) {
  const uint8_t* id = m.writerId();
  if (isEntity(id, kSedpPublicationsWriter)) {
    return kSedpPublicationsWriter;
  }
  if (isEntity(id, kSedpSubscriptionsWriter)) {
    return kSedpSubscriptionsWriter;
  }
  return std::nullopt;
}

}  // namespace

void HeartbeatGate::onAckNack(uint32_t peer, uint32_t incarnation, uint32_t writer, int64_t base) {
  // Two incarnations answering for one index (a restart, or a participant that claims another's
  // index): which one a heartbeat's port reaches is unknown, so that peer is never gated again.
  auto [seen, first] = incarnation_.try_emplace(peer, incarnation);
  if (!first && seen->second != incarnation) {
    contested_.insert(peer);
  }
  State& s = state_[{peer, writer}];
  if (s.incarnation != incarnation) {
    s = State{};
    s.incarnation = incarnation;
  }
  s.acked_below = base;  // the latest answer, not the highest: a re-created reader starts at 1
}

bool HeartbeatGate::allow(uint32_t peer, uint32_t writer, int64_t last, Clock::time_point now) {
  auto it = state_.find({peer, writer});
  if (it == state_.end() || contested_.count(peer) != 0) {
    return true;  // never answered (suppressing these too measured slower: docs/dds.md), or
                  // contested
  }
  State& s = it->second;
  const bool holds_all = s.acked_below > last;
  const bool refresh_due = !s.last_sent || now - *s.last_sent >= refresh_;
  if (holds_all && s.passes >= first_passes_ && !refresh_due) {
    ++suppressed_;
    return false;
  }
  ++s.passes;
  s.last_sent = now;
  return true;
}

std::vector<std::pair<uint32_t, int64_t>> sedpHeartbeats(const uint8_t* data, uint32_t size) {
  std::vector<std::pair<uint32_t, int64_t>> beats;
  bool only_heartbeats = true;
  const bool whole = forEachSubmessage(data, size, [&](const WireSubmessage& m) {
    if (isDecoration(m.id)) {
      return true;
    }
    const std::optional<uint32_t> writer = sedpWriter(m);
    // readerId, writerId, firstSN, lastSN, count
    if (m.id != rtps_id::kHeartbeat || !writer || m.body_size < 28) {
      only_heartbeats = false;
      return false;
    }
    beats.emplace_back(*writer, m.sequence(16));
    return true;
  });
  if (!whole || !only_heartbeats) {
    beats.clear();
  }
  return beats;
}

std::vector<std::pair<uint32_t, int64_t>> sedpAckNacks(const uint8_t* data, uint32_t size) {
  std::vector<std::pair<uint32_t, int64_t>> acks;
  forEachSubmessage(data, size, [&](const WireSubmessage& m) {
    // readerId, writerId, bitmapBase, numBits, bitmap, count
    if (m.id == rtps_id::kAckNack && m.body_size >= 20) {
      if (const std::optional<uint32_t> writer = sedpWriter(m)) {
        acks.emplace_back(*writer, m.sequence(8));
      }
    }
    return true;
  });
  return acks;
}

}  // namespace flip::transport::detail
