// The DDS state of one participant, shared by the Participant handle and its endpoints so that
// entities are deleted only when the last user is gone.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "discovery_gates.hpp"
#include "emulated_transport.hpp"
#include "flip/common/result.hpp"
#include "flip/transport/participant.hpp"
#include "log_limiter.hpp"
#include "rtps_census.hpp"

namespace flip::transport::detail {

namespace dds = eprosima::fastdds::dds;

// Tracks which FLIP participants of the domain are alive. In a secured run only those that also
// authenticated count: discovery (SPDP) is plain and reports anyone who claims an identity.
class DiscoveryListener : public dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::shared_ptr<const protocol::SenderDirectory> senders)
      : senders_(std::move(senders)) {}
  void on_participant_discovery(dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(
      dds::DomainParticipant* participant,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
  std::vector<uint32_t> alive() const;

 private:
  std::shared_ptr<const protocol::SenderDirectory> senders_;
  mutable std::mutex mutex_;
  std::map<protocol::GuidPrefix, uint32_t> alive_;  // prefix -> participant index
  std::set<protocol::GuidPrefix> authenticated_;    // secured runs only
};

// Accepted / rejected sample counters that many threads update.
struct AtomicCounts {
  std::atomic<uint64_t> accepted{0};
  std::array<std::atomic<uint64_t>, protocol::kSampleCheckCount> by_reason{};

  void add(protocol::SampleCheck check);
  protocol::RejectionCounts snapshot() const;
};

struct ParticipantCore {
  // `prefix_index` is the index the GUID prefix carries (config.participant_index except for
  // Participant::createClaiming).
  ParticipantCore(const ParticipantConfig& cfg, uint32_t incarnation, uint32_t prefix_index);
  ~ParticipantCore();

  // The topic of `name`, created (and its type registered) on first use. Caller holds `mutex`.
  Result<dds::Topic*> topic(const std::string& name, const dds::TypeSupport& type);
  protocol::NetworkCounters networkCounters() const;  // emulated network plus the gates' savings
  protocol::NetworkStats networkStats() const;

  ParticipantConfig config;
  protocol::ValidationParams validation;
  protocol::GuidPrefix prefix;  // the one Fast DDS uses, once the participant exists
  std::shared_ptr<const protocol::SenderDirectory> senders;  // who a GUID prefix belongs to
  std::shared_ptr<EmulatorHub> hub;
  std::shared_ptr<DiscoveryGates> gates;  // null when both gates are off
  std::shared_ptr<RtpsCensus> census;     // null without a census directory
  LogLimiter log;
  AtomicCounts counts;  // all readers, including deleted ones
  DiscoveryListener listener;
  dds::GuardCondition wake_condition;
  dds::WaitSet waitset;  // every reader's data-available condition plus wake_condition
  std::mutex mutex;      // entity creation and deletion
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::Topic*> topics;
  eprosima::fastrtps::rtps::PortParameters ports;  // of the profile in use
};

inline eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds timeout) {
  timeout = std::max(timeout, std::chrono::nanoseconds(0));
  const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  return {static_cast<int32_t>(secs.count()), static_cast<uint32_t>((timeout - secs).count())};
}

// The built-in profile (idl/flip_dds_profile.xml, embedded at build time).
extern const char kBuiltinProfileXml[];

}  // namespace flip::transport::detail
