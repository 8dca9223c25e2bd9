// RTPS traffic census: what a participant sends and receives, by submessage kind and by the
// builtin or user endpoint family it belongs to. A diagnostic for discovery cost (docs/dds.md),
// on when ParticipantConfig::census_dir is set (FLIP_DDS_CENSUS=<dir>): the participant writes
// <dir>/census-<index>.json at the end, with its counts in 5-second buckets since it was created.
// CensusTransport (census_transport.hpp) is the layer that feeds it.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace flip::transport::detail {

// What one RTPS submessage is about. The family is judged by the writer entity id.
enum class RtpsFamily : uint8_t {
  kSpdp,
  kSedpPublications,
  kSedpSubscriptions,
  kLiveliness,
  kOtherBuiltin,
  kUser,
  kCount
};
enum class RtpsKind : uint8_t { kData, kDataFrag, kHeartbeat, kAckNack, kGap, kOther, kCount };

struct RtpsSubmessage {
  RtpsKind kind = RtpsKind::kOther;
  RtpsFamily family = RtpsFamily::kOtherBuiltin;
};

// The entity-carrying submessages of one datagram (INFO_* are skipped); stops at the first
// malformed length. Pure: no Fast DDS types.
std::vector<RtpsSubmessage> parseSubmessages(const uint8_t* data, uint32_t size);

const char* familyName(RtpsFamily family);
const char* kindName(RtpsKind kind);

class RtpsCensus {
 public:
  static constexpr int kBucketSeconds = 5;
  static constexpr int kBuckets = 64;  // 320 s; later traffic lands in the last bucket

  RtpsCensus(uint32_t self_index, std::string directory);
  ~RtpsCensus();  // writes <directory>/census-<index>.json
  RtpsCensus(const RtpsCensus&) = delete;
  RtpsCensus& operator=(const RtpsCensus&) = delete;

  // A datagram sent to `destinations` locators, or received.
  void onSend(const uint8_t* data, uint32_t size, uint32_t destinations);
  void onReceive(const uint8_t* data, uint32_t size);

 private:
  static constexpr size_t kCells =
      static_cast<size_t>(RtpsFamily::kCount) * static_cast<size_t>(RtpsKind::kCount);
  struct Bucket {
    std::array<std::atomic<uint64_t>, kCells> sent{};
    std::array<std::atomic<uint64_t>, kCells> received{};
    std::atomic<uint64_t> datagrams_sent{0};
    std::atomic<uint64_t> datagrams_received{0};
  };
  Bucket& bucketNow();
  void write() const;

  uint32_t self_index_;
  std::string directory_;
  std::chrono::steady_clock::time_point start_;
  std::vector<Bucket> buckets_;
};

}  // namespace flip::transport::detail
