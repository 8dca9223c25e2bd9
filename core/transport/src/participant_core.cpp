// Shared participant state: discovery bookkeeping, counters, lazily created topics, teardown.
#include "participant_core.hpp"

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace flip::transport::detail {
namespace {

std::shared_ptr<const protocol::SenderDirectory> directoryOf(const SecurityConfig& security) {
  auto directory = std::make_shared<protocol::SenderDirectory>();
  if (security.enabled) {
    for (const auto& [tag, index] : security.identities) {
      directory->addIdentity(tag, index);
    }
  }
  return directory;
}

}  // namespace

void DiscoveryListener::on_participant_discovery(
    dds::DomainParticipant* /*participant*/,
    eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  protocol::GuidPrefix prefix;
  std::copy(std::begin(info.info.m_guid.guidPrefix.value),
            std::end(info.info.m_guid.guidPrefix.value), prefix.begin());
  const std::optional<protocol::SenderId> sender = senders_->resolve(prefix.data());
  if (!sender) {
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  switch (info.status) {
    case Status::DISCOVERED_PARTICIPANT:
    case Status::CHANGED_QOS_PARTICIPANT:
      alive_[prefix] = sender->index;
      break;
    case Status::REMOVED_PARTICIPANT:
    case Status::DROPPED_PARTICIPANT:
      alive_.erase(prefix);
      authenticated_.erase(prefix);
      break;
  }
}

void DiscoveryListener::onParticipantAuthentication(
    dds::DomainParticipant* /*participant*/,
    eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
  protocol::GuidPrefix prefix;
  std::copy(std::begin(info.guid.guidPrefix.value), std::end(info.guid.guidPrefix.value),
            prefix.begin());
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == Status::AUTHORIZED_PARTICIPANT) {
    authenticated_.insert(prefix);
  } else {
    authenticated_.erase(prefix);
  }
}

std::vector<uint32_t> DiscoveryListener::alive() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<uint32_t> indices;
  indices.reserve(alive_.size());
  for (const auto& entry : alive_) {
    if (senders_->secured() && authenticated_.count(entry.first) == 0) {
      continue;
    }
    indices.push_back(entry.second);
  }
  std::sort(indices.begin(), indices.end());
  return indices;
}

void AtomicCounts::add(protocol::SampleCheck check) {
  if (check == protocol::SampleCheck::kOk) {
    accepted.fetch_add(1, std::memory_order_relaxed);
  } else {
    by_reason[static_cast<size_t>(check)].fetch_add(1, std::memory_order_relaxed);
  }
}

protocol::RejectionCounts AtomicCounts::snapshot() const {
  protocol::RejectionCounts counts;
  counts.accepted = accepted.load(std::memory_order_relaxed);
  for (size_t i = 0; i < protocol::kSampleCheckCount; ++i) {
    counts.by_reason[i] = by_reason[i].load(std::memory_order_relaxed);
  }
  return counts;
}

ParticipantCore::ParticipantCore(const ParticipantConfig& cfg, uint32_t incarnation,
                                 uint32_t prefix_index)
    : config(cfg),
      validation(cfg.validation),
      prefix(protocol::makeGuidPrefix(prefix_index, incarnation)),
      senders(directoryOf(cfg.security)),
      hub(std::make_shared<EmulatorHub>(cfg.emulation, cfg.participant_index, senders)),
      log(cfg.log),
      listener(senders) {
  config.incarnation = incarnation;
  if (validation.agent_count == 0) {
    validation.agent_count = cfg.agent_count;
  }
  if (validation.participant_count == 0) {
    validation.participant_count = cfg.participant_count;
  }
  waitset.attach_condition(wake_condition);
}

ParticipantCore::~ParticipantCore() {
  waitset.detach_condition(wake_condition);
  if (participant != nullptr) {
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
}

Result<dds::Topic*> ParticipantCore::topic(const std::string& name, const dds::TypeSupport& type) {
  if (auto it = topics.find(name); it != topics.end()) {
    return it->second;
  }
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
    return Error{name + ": could not register type " + type.get_type_name()};
  }
  dds::Topic* created =
      participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    return Error{name + ": could not create the topic"};
  }
  topics.emplace(name, created);
  return created;
}

protocol::NetworkCounters ParticipantCore::networkCounters() const {
  protocol::NetworkCounters counters = hub->counters();
  if (gates) {
    counters.announcements_suppressed = gates->announcementsSuppressed();
    counters.heartbeats_suppressed = gates->heartbeatsSuppressed();
  }
  return counters;
}

protocol::NetworkStats ParticipantCore::networkStats() const {
  const protocol::NetworkCounters net = hub->counters();
  const protocol::RejectionCounts samples = counts.snapshot();
  protocol::NetworkStats stats;
  stats.datagrams_received = net.total.received;
  stats.datagrams_dropped = net.total.dropped();
  stats.datagrams_delayed = net.total.delayed;
  stats.delay_mean_ms = net.total.delayMean() * 1e3;
  stats.samples_accepted = samples.accepted;
  stats.samples_rejected = samples.rejected();
  return stats;
}

}  // namespace flip::transport::detail
