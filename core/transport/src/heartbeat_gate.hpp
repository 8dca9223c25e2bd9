// Drops discovery heartbeats that a peer has already answered.
//
// A Fast DDS 2.9 SEDP writer heartbeats every matched reader once a second (period fixed in
// EDPSimple.cpp) as long as any one of them has not acknowledged everything, and each heartbeat
// draws an ACKNACK back. While a large swarm is still discovering there is always a new,
// unacknowledged reader, so every pair trades two datagrams a second: 3.5 of the 4.6 million
// datagrams of a 120-agent start (docs/dds.md). The gate remembers, per peer and builtin writer,
// the last ACKNACK's base (everything below it arrived) and suppresses a heartbeat whose last
// sequence number the peer already holds, once the peer's reader has had `first_passes`
// heartbeats (a 2.9 reader keeps sending preemptive ACKNACKs until it hears one) and except one
// every `refresh`. New data always passes: its sequence numbers are above the ack. A peer index
// answered for by two incarnations (a restart, an impersonator) is no longer gated.
// Pure: no Fast DDS types, no clock of its own.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace flip::transport::detail {

class HeartbeatGate {
 public:
  using Clock = std::chrono::steady_clock;

  HeartbeatGate(Clock::duration refresh, int first_passes)
      : refresh_(refresh), first_passes_(first_passes) {}

  // Peer `peer` (incarnation `incarnation`) says it holds every change of our builtin writer
  // `writer` below `base`.
  void onAckNack(uint32_t peer, uint32_t incarnation, uint32_t writer, int64_t base);

  // May a heartbeat of `writer` announcing changes up to `last` go to `peer`? Records the send.
  bool allow(uint32_t peer, uint32_t writer, int64_t last, Clock::time_point now);

  uint64_t suppressed() const { return suppressed_; }

 private:
  struct State {
    uint32_t incarnation = 0;
    int64_t acked_below = 0;  // 0: nothing acknowledged yet
    int passes = 0;           // heartbeats sent since this reader's first ACKNACK
    std::optional<Clock::time_point> last_sent;
  };
  Clock::duration refresh_;
  int first_passes_;
  std::map<std::pair<uint32_t, uint32_t>, State> state_;  // (peer, writer)
  std::map<uint32_t, uint32_t> incarnation_;              // the first that answered, per peer
  std::set<uint32_t> contested_;                          // peers answered for by two
  uint64_t suppressed_ = 0;
};

// The SEDP heartbeats of a datagram that carries nothing else (INFO_*, padding and vendor
// submessages aside): (writer entity, last sequence number) each; empty otherwise.
std::vector<std::pair<uint32_t, int64_t>> sedpHeartbeats(const uint8_t* data, uint32_t size);

// The ACKNACKs to SEDP writers in a datagram: (writer entity, bitmap base) each.
std::vector<std::pair<uint32_t, int64_t>> sedpAckNacks(const uint8_t* data, uint32_t size);

}  // namespace flip::transport::detail
