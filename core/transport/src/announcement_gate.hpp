// Thins out Fast DDS 2.9's repeated participant announcements (SPDP DATA(p)).
//
// Each time a 2.9 participant discovers a peer it resends its unchanged announcement to every
// peer it knows (StatelessWriter::matched_reader_add marks its history unsent), so a start of N
// participants costs O(N^3) datagrams: 3.2 million at 120 agents, more than half lost to full
// receive buffers (docs/dds.md). Per destination, an unchanged announcement passes when
//  - it is the first since a new incarnation of that peer was heard (the peer is up), or
//  - `min_interval` passed, once the peer talks endpoint discovery (SEDP) with us: it has our
//    announcement, and Fast DDS's periodic ones keep its lease; or
//  - before that, `min_interval / 6` after the first copy, then twice as long after each further
//    one (at most `min_interval`): a peer just heard from may not have its discovery reader yet
//    (measured: a 10 s stall at 20 participants when the first copy was the only one), and a copy
//    every min_interval / 6 to every peer that has not answered yet was most of a 240-agent
//    start's 5 million datagrams (docs/dds.md).
// And with a `data_refresh` (zero: off), a peer that user data flows to and from is sent one
// unchanged announcement per data_refresh, once its copies went out at the rules above for
// data_refresh: every RTPS message renews the sender's lease in Fast DDS 2.9, so our data keeps
// the peer's lease on us, and its data says it matched our readers. The periodic announcements
// to every peer are most of a large run's discovery traffic in flight (docs/dds.md).
// A changed announcement always passes. Pure: no Fast DDS types, no clock of its own.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <unordered_map>

namespace flip::transport::detail {

class AnnouncementGate {
 public:
  using Clock = std::chrono::steady_clock;

  explicit AnnouncementGate(Clock::duration min_interval, Clock::duration data_refresh = {})
      : min_interval_(min_interval), data_refresh_(data_refresh) {}

  // An announcement from participant `index` arrived: a new incarnation knows nothing of us.
  void announcementFrom(uint32_t index, uint32_t incarnation);
  // Endpoint-discovery traffic from participant `index` arrived: it has our announcement.
  void knownBy(uint32_t index, uint32_t incarnation);
  // User data from participant `index` arrived (it matched one of our readers).
  void dataFrom(uint32_t index, uint32_t incarnation, Clock::time_point now);
  // We sent something other than an announcement to participant `index` (it renews our lease).
  void dataTo(uint32_t index, Clock::time_point now);

  // May an announcement with `content_hash` go to `destination` (an address and port), which is
  // participant `peer_index` of the run when known? Records the send when it may.
  bool allow(uint64_t destination, std::optional<uint32_t> peer_index, uint64_t content_hash,
             Clock::time_point now);

  uint64_t suppressed() const { return suppressed_; }
  uint64_t passed() const { return passed_; }

 private:
  struct Sent {
    uint64_t content_hash = 0;
    uint64_t peer_generation = 0;  // of the peer when this copy went out
    Clock::time_point at;
    Clock::time_point since;  // the first copy of this content to this generation
    uint32_t unanswered = 0;  // copies of this content to this generation before it knew us
  };
  struct Peer {
    uint32_t incarnation = 0;
    bool knows_us = false;
    uint64_t generation = 0;                     // rises with every new incarnation heard
    bool contested = false;                      // two incarnations claimed this index
    std::optional<Clock::time_point> data_from;  // of this incarnation
  };
  // User data went both ways with participant `index` within half a data_refresh.
  bool dataBothWays(uint32_t index, const Peer& peer, Clock::time_point now) const;

  Clock::duration min_interval_;
  Clock::duration data_refresh_;
  std::unordered_map<uint32_t, Peer> peers_;
  std::unordered_map<uint64_t, Sent> sent_;
  std::unordered_map<uint32_t, Clock::time_point> data_to_;  // participant index -> last send
  uint64_t suppressed_ = 0;
  uint64_t passed_ = 0;
};

// FNV-1a over the announcement's DATA submessages, or nullopt when the datagram carries anything
// but SPDP DATA (INFO_TS, INFO_DST and padding aside). The timestamp is excluded, so a resent
// announcement hashes the same.
std::optional<uint64_t> spdpAnnouncementHash(const uint8_t* data, uint32_t size);

}  // namespace flip::transport::detail
