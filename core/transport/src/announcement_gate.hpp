// Thins out Fast DDS 2.9's repeated participant announcements (SPDP DATA(p)).
//
// Each time a 2.9 participant discovers a peer it resends its unchanged announcement to every
// peer it knows (StatelessWriter::matched_reader_add marks its history unsent), so a start of N
// participants costs O(N^3) datagrams: 3.4 million at 120 agents, more than half lost to full
// receive buffers (docs/dds.md). A peer needs our announcement once it is up; before that every
// copy is lost anyway. The gate lets an unchanged announcement through to a destination when
// (a) it is the first since we last heard from a new incarnation of that peer (so it is up and
// this copy arrives), or (b) `min_interval` passed since the last copy (kernel drops and Fast DDS's
// own periodic announcements). Changed announcements always pass. Pure: no Fast DDS types, no
// clock of its own.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <unordered_map>

namespace flip::transport::detail {

class AnnouncementGate {
 public:
  using Clock = std::chrono::steady_clock;

  explicit AnnouncementGate(Clock::duration min_interval) : min_interval_(min_interval) {}

  // A datagram from participant `index`, incarnation `incarnation`, arrived.
  void heardFrom(uint32_t index, uint32_t incarnation);

  // May an announcement with `content_hash` go to `destination` (an address and port), which is
  // participant `peer_index` of the run when known? Records the send when it may.
  bool allow(uint64_t destination, std::optional<uint32_t> peer_index, uint64_t content_hash,
             Clock::time_point now);

  uint64_t suppressed() const { return suppressed_; }
  uint64_t passed() const { return passed_; }

 private:
  struct Sent {
    uint64_t content_hash = 0;
    uint64_t heard_generation = 0;  // of the peer when this copy went out
    Clock::time_point at;
  };
  struct Heard {
    uint32_t incarnation = 0;
    uint64_t generation = 0;  // rises with every new incarnation heard
  };

  Clock::duration min_interval_;
  std::unordered_map<uint32_t, Heard> heard_;
  std::unordered_map<uint64_t, Sent> sent_;
  uint64_t suppressed_ = 0;
  uint64_t passed_ = 0;
};

// FNV-1a over the announcement's DATA submessages, or nullopt when the datagram carries anything
// but SPDP DATA (INFO_TS, INFO_DST and padding aside). The timestamp is excluded, so a resent
// announcement hashes the same.
std::optional<uint64_t> spdpAnnouncementHash(const uint8_t* data, uint32_t size);

}  // namespace flip::transport::detail
