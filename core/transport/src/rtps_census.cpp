// RTPS census: a tolerant submessage walker and per-bucket counters written as JSON.
#include "rtps_census.hpp"

#include <cstring>
#include <fstream>
#include <utility>

#include "rtps_wire.hpp"

namespace flip::transport::detail {
namespace {

RtpsKind kindOf(uint8_t id) {
  switch (id) {
    case 0x15:
      return RtpsKind::kData;
    case 0x16:
      return RtpsKind::kDataFrag;
    case 0x07:
    case 0x13:
      return RtpsKind::kHeartbeat;  // HEARTBEAT, HEARTBEAT_FRAG
    case 0x06:
    case 0x12:
      return RtpsKind::kAckNack;  // ACKNACK, NACK_FRAG
    case 0x08:
      return RtpsKind::kGap;
    default:
      return RtpsKind::kOther;
  }
}

RtpsFamily familyOf(const uint8_t* writer_id) {
  const uint32_t key =
      (uint32_t{writer_id[0]} << 16) | (uint32_t{writer_id[1]} << 8) | uint32_t{writer_id[2]};
  const uint8_t kind = writer_id[3];
  if ((kind & 0xc0) != 0xc0) {
    return RtpsFamily::kUser;
  }
  switch (key) {
    case 0x000100:
      return RtpsFamily::kSpdp;
    case 0x000003:
      return RtpsFamily::kSedpPublications;
    case 0x000004:
      return RtpsFamily::kSedpSubscriptions;
    case 0x000200:
      return RtpsFamily::kLiveliness;
    default:
      return RtpsFamily::kOtherBuiltin;
  }
}

}  // namespace

std::vector<RtpsSubmessage> parseSubmessages(const uint8_t* data, uint32_t size) {
  std::vector<RtpsSubmessage> out;
  forEachSubmessage(data, size, [&](const WireSubmessage& m) {
    const RtpsKind kind = kindOf(m.id);
    if (kind != RtpsKind::kOther) {
      const uint8_t* writer = m.writerId();
      if (writer == nullptr) {
        return false;
      }
      out.push_back({kind, familyOf(writer)});
    }
    return true;
  });
  return out;
}

const char* familyName(RtpsFamily family) {
  static constexpr const char* kNames[] = {"spdp",       "sedp_pub",      "sedp_sub",
                                           "liveliness", "other_builtin", "user"};
  return kNames[static_cast<size_t>(family)];
}

const char* kindName(RtpsKind kind) {
  static constexpr const char* kNames[] = {"data",    "data_frag", "heartbeat",
                                           "acknack", "gap",       "other"};
  return kNames[static_cast<size_t>(kind)];
}

RtpsCensus::RtpsCensus(uint32_t self_index, std::string directory)
    : self_index_(self_index),
      directory_(std::move(directory)),
      start_(std::chrono::steady_clock::now()),
      buckets_(kBuckets) {}

RtpsCensus::~RtpsCensus() { write(); }

RtpsCensus::Bucket& RtpsCensus::bucketNow() {
  const auto elapsed =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - start_)
          .count();
  const auto index = std::min<long long>(elapsed / kBucketSeconds, kBuckets - 1);
  return buckets_[static_cast<size_t>(index)];
}

void RtpsCensus::onSend(const uint8_t* data, uint32_t size, uint32_t destinations) {
  Bucket& bucket = bucketNow();
  bucket.datagrams_sent.fetch_add(destinations, std::memory_order_relaxed);
  for (const RtpsSubmessage& m : parseSubmessages(data, size)) {
    const size_t cell = static_cast<size_t>(m.family) * static_cast<size_t>(RtpsKind::kCount) +
                        static_cast<size_t>(m.kind);
    bucket.sent[cell].fetch_add(destinations, std::memory_order_relaxed);
  }
}

void RtpsCensus::onReceive(const uint8_t* data, uint32_t size) {
  Bucket& bucket = bucketNow();
  bucket.datagrams_received.fetch_add(1, std::memory_order_relaxed);
  for (const RtpsSubmessage& m : parseSubmessages(data, size)) {
    const size_t cell = static_cast<size_t>(m.family) * static_cast<size_t>(RtpsKind::kCount) +
                        static_cast<size_t>(m.kind);
    bucket.received[cell].fetch_add(1, std::memory_order_relaxed);
  }
}

void RtpsCensus::write() const {
  std::ofstream out(directory_ + "/census-" + std::to_string(self_index_) + ".json");
  out << "{\"index\": " << self_index_ << ", \"bucket_s\": " << kBucketSeconds
      << ", \"buckets\": [";
  auto cells = [&](const std::array<std::atomic<uint64_t>, kCells>& counts) {
    out << "{";
    bool first = true;
    for (size_t f = 0; f < static_cast<size_t>(RtpsFamily::kCount); ++f) {
      for (size_t k = 0; k < static_cast<size_t>(RtpsKind::kCount); ++k) {
        const uint64_t n = counts[f * static_cast<size_t>(RtpsKind::kCount) + k].load();
        if (n == 0) {
          continue;
        }
        out << (first ? "" : ", ") << "\"" << familyName(static_cast<RtpsFamily>(f)) << "/"
            << kindName(static_cast<RtpsKind>(k)) << "\": " << n;
        first = false;
      }
    }
    out << "}";
  };
  for (size_t b = 0; b < buckets_.size(); ++b) {
    const Bucket& bucket = buckets_[b];
    out << (b == 0 ? "" : ", ") << "{\"datagrams_sent\": " << bucket.datagrams_sent.load()
        << ", \"datagrams_received\": " << bucket.datagrams_received.load() << ", \"sent\": ";
    cells(bucket.sent);
    out << ", \"received\": ";
    cells(bucket.received);
    out << "}";
  }
  out << "]}\n";
}

}  // namespace flip::transport::detail
