// Typed writers and readers: encode and write; take every sample, keep valid_data, check the
// sender, decode and validate, enforce newer sequences per writer, count and log the drops.
#include <algorithm>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <limits>
#include <type_traits>

#include "flip/common/fnv1a.hpp"
#include "participant_core.hpp"
#include "static_discovery.hpp"
#include "topic_traits.hpp"

namespace flip::transport {
namespace detail {
namespace {

// A writer that has been silent this long loses its agent's trajectories to another writer (a
// restarted agent, which must rejoin within seconds): three replanning periods of a flying agent.
constexpr int64_t kTakeoverAfterNs = 3'000'000'000;

int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// FNV-1a over the writer GUID (prefix and entity id).
uint64_t writerKey(const eprosima::fastrtps::rtps::GUID_t& guid) {
  const uint64_t h = fnv1a(kFnv1aOffset, guid.guidPrefix.value, sizeof(guid.guidPrefix.value));
  return fnv1a(h, guid.entityId.value, sizeof(guid.entityId.value));
}

// Counts matched endpoints of other participants (a participant's own reader matches its own
// writer of the same topic). DataWriter::get_matched_subscriptions is unsupported in 2.9.
class MatchCounter : public dds::DataWriterListener, public dds::DataReaderListener {
 public:
  explicit MatchCounter(const protocol::GuidPrefix& own) : own_(own) {}

  void on_publication_matched(dds::DataWriter* /*writer*/,
                              const dds::PublicationMatchedStatus& s) override {
    update(s.last_subscription_handle, s.current_count_change);
  }
  void on_subscription_matched(dds::DataReader* /*reader*/,
                               const dds::SubscriptionMatchedStatus& s) override {
    update(s.last_publication_handle, s.current_count_change);
  }
  uint32_t remote() const { return static_cast<uint32_t>(std::max(0, remote_.load())); }

 private:
  void update(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, int32_t change) {
    const eprosima::fastrtps::rtps::GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(handle);
    if (!std::equal(own_.begin(), own_.end(), std::begin(guid.guidPrefix.value))) {
      remote_ += change;
    }
  }

  protocol::GuidPrefix own_;
  std::atomic<int32_t> remote_{0};
};

template <typename Wire>
std::string describe(const std::optional<protocol::SenderId>& sender, const Wire& sample) {
  std::string text =
      sender ? "from participant " + std::to_string(sender->index) : "from a foreign participant";
  if constexpr (std::is_same_v<Wire, wire::Trajectory_>) {
    text +=
        ", agent_id " + std::to_string(sample.agent_id()) + ", seq " + std::to_string(sample.seq());
  }
  return text;
}

}  // namespace

template <typename T>
struct WriterImpl {
  using Traits = TopicTraits<T>;
  explicit WriterImpl(std::shared_ptr<ParticipantCore> c)
      : core(std::move(c)), matches(core->prefix) {}

  std::shared_ptr<ParticipantCore> core;
  MatchCounter matches;  // outlives `writer`
  dds::DataWriter* writer = nullptr;
  std::string topic = Traits::kTopic;
  std::mutex mutex;
  typename Traits::Wire scratch;

  ~WriterImpl() {
    if (writer != nullptr) {
      std::lock_guard<std::mutex> lock(core->mutex);
      core->publisher->delete_datawriter(writer);
    }
  }
};

template <typename T>
struct ReaderImpl {
  using Traits = TopicTraits<T>;
  explicit ReaderImpl(std::shared_ptr<ParticipantCore> c)
      : core(std::move(c)), matches(core->prefix) {}

  std::shared_ptr<ParticipantCore> core;
  MatchCounter matches;  // outlives `reader`
  dds::DataReader* reader = nullptr;
  std::string topic = Traits::kTopic;
  dds::WaitSet waitset;  // this reader's condition plus the participant's wake condition
  std::mutex mutex;      // take() is serialised: scratch sample and sequence tracker
  typename Traits::Wire scratch;
  protocol::SequenceTracker sequences;
  protocol::SourceArbiter speakers{kTakeoverAfterNs};  // trajectories: one writer per agent id
  std::atomic<double> now{std::numeric_limits<double>::quiet_NaN()};
  AtomicCounts counts;

  ~ReaderImpl() {
    waitset.detach_condition(core->wake_condition);
    if (reader != nullptr) {
      waitset.detach_condition(reader->get_statuscondition());
      std::lock_guard<std::mutex> lock(core->mutex);
      core->waitset.detach_condition(reader->get_statuscondition());
      core->subscriber->delete_datareader(reader);
    }
  }
};

}  // namespace detail

template <typename T>
Writer<T>::Writer(std::unique_ptr<detail::WriterImpl<T>> impl) : impl_(std::move(impl)) {}

template <typename T>
Writer<T>::~Writer() = default;

template <typename T>
Status Writer<T>::publish(const T& sample) {
  detail::WriterImpl<T>& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  detail::encode(sample, d.scratch);
  d.scratch.wall_stamp_ns(detail::wallNowNs());
  if constexpr (std::is_same_v<T, protocol::AgentTrajectory>) {
    detail::encode(d.core->networkStats(), d.scratch.network());
  }
  const ReturnCode_t rc = d.writer->write(&d.scratch, detail::dds::HANDLE_NIL);
  if (rc != ReturnCode_t::RETCODE_OK) {
    return Error{d.topic + ": write failed (DDS return code " + std::to_string(rc()) + ")"};
  }
  return Status::success();
}

template <typename T>
uint32_t Writer<T>::matchedReaders() const {
  return impl_->matches.remote();
}

template <typename T>
const std::string& Writer<T>::topic() const {
  return impl_->topic;
}

template <typename T>
Reader<T>::Reader(std::unique_ptr<detail::ReaderImpl<T>> impl) : impl_(std::move(impl)) {}

template <typename T>
Reader<T>::~Reader() = default;

template <typename T>
size_t Reader<T>::take(std::vector<T>& out, std::vector<protocol::ReceiveInfo>* infos) {
  detail::ReaderImpl<T>& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  size_t appended = 0;
  detail::dds::SampleInfo info;
  while (d.reader->take_next_sample(&d.scratch, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) {
      continue;
    }
    const auto& guid = info.sample_identity.writer_guid();
    if (std::equal(d.core->prefix.begin(), d.core->prefix.end(),
                   std::begin(guid.guidPrefix.value))) {
      continue;  // this participant's own sample (its writer matches its reader)
    }
    const std::optional<protocol::SenderId> sender =
        d.core->senders->resolve(guid.guidPrefix.value);
    protocol::SampleCheck check =
        protocol::checkSender(sender, detail::TopicTraits<T>::kPublisher, d.core->validation);
    T value;
    if (check == protocol::SampleCheck::kOk) {
      const detail::DecodeContext ctx{d.core->validation, *sender,
                                      d.now.load(std::memory_order_relaxed)};
      check = detail::decode(d.scratch, ctx, value);
    }
    const uint64_t writer = detail::writerKey(guid);
    if constexpr (std::is_same_v<T, protocol::AgentTrajectory>) {
      if (check == protocol::SampleCheck::kOk) {
        check = d.speakers.admit(value.agent_id, writer, detail::steadyNowNs());
      }
    }
    if (check == protocol::SampleCheck::kOk) {
      check = d.sequences.admit(writer, detail::sequenceOf(value));
    }
    d.counts.add(check);
    d.core->counts.add(check);
    if (check == protocol::SampleCheck::kRepeat) continue;  // a copy of a sample already taken
    if (check != protocol::SampleCheck::kOk) {
      d.core->log.report(d.topic + ": " + toString(check), detail::describe(sender, d.scratch));
      continue;
    }
    if (infos != nullptr) {
      infos->push_back(
          protocol::ReceiveInfo{*sender, info.source_timestamp.to_ns(), detail::wallNowNs()});
    }
    out.push_back(std::move(value));
    ++appended;
  }
  return appended;
}

template <typename T>
WaitResult Reader<T>::wait(std::chrono::nanoseconds timeout) {
  detail::dds::ConditionSeq active;
  if (impl_->waitset.wait(active, detail::toDuration(timeout)) != ReturnCode_t::RETCODE_OK) {
    return WaitResult::kTimeout;
  }
  return impl_->core->wake_condition.get_trigger_value() ? WaitResult::kWoken : WaitResult::kData;
}

template <typename T>
void Reader<T>::setSimTime(double now) {
  impl_->now.store(now, std::memory_order_relaxed);
}

template <typename T>
protocol::RejectionCounts Reader<T>::counts() const {
  return impl_->counts.snapshot();
}

template <typename T>
uint32_t Reader<T>::matchedWriters() const {
  return impl_->matches.remote();
}

template <typename T>
const std::string& Reader<T>::topic() const {
  return impl_->topic;
}

template <typename T>
Result<std::unique_ptr<Writer<T>>> Participant::createWriter() {
  using Traits = detail::TopicTraits<T>;
  auto impl = std::make_unique<detail::WriterImpl<T>>(core_);
  std::lock_guard<std::mutex> lock(core_->mutex);
  Result<detail::dds::Topic*> topic =
      core_->topic(Traits::kTopic, detail::dds::TypeSupport(new typename Traits::PubSub()));
  if (!topic) {
    return topic.error();
  }
  detail::dds::DataWriterQos qos;
  if (core_->publisher->get_datawriter_qos_from_profile(Traits::kProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return Error{std::string(Traits::kTopic) + ": no data_writer profile '" + Traits::kProfile +
                 "'"};
  }
  qos.endpoint().user_defined_id = detail::staticUserId(
      core_->config.participant_index, detail::endpointSlot(Traits::kTopicSlot, /*writer=*/true));
  impl->writer = core_->publisher->create_datawriter(
      *topic, qos, &impl->matches, detail::dds::StatusMask::publication_matched());
  if (impl->writer == nullptr) {
    return Error{std::string(Traits::kTopic) +
                 ": could not create the data writer (inconsistent QoS?)"};
  }
  return std::make_unique<Writer<T>>(std::move(impl));
}

template <typename T>
Result<std::unique_ptr<Reader<T>>> Participant::createReader() {
  using Traits = detail::TopicTraits<T>;
  auto impl = std::make_unique<detail::ReaderImpl<T>>(core_);
  impl->waitset.attach_condition(core_->wake_condition);
  std::lock_guard<std::mutex> lock(core_->mutex);
  Result<detail::dds::Topic*> topic =
      core_->topic(Traits::kTopic, detail::dds::TypeSupport(new typename Traits::PubSub()));
  if (!topic) {
    return topic.error();
  }
  detail::dds::DataReaderQos qos;
  if (core_->subscriber->get_datareader_qos_from_profile(Traits::kProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return Error{std::string(Traits::kTopic) + ": no data_reader profile '" + Traits::kProfile +
                 "'"};
  }
  qos.endpoint().user_defined_id = detail::staticUserId(
      core_->config.participant_index, detail::endpointSlot(Traits::kTopicSlot, /*writer=*/false));
  impl->reader = core_->subscriber->create_datareader(
      *topic, qos, &impl->matches, detail::dds::StatusMask::subscription_matched());
  if (impl->reader == nullptr) {
    return Error{std::string(Traits::kTopic) +
                 ": could not create the data reader (inconsistent QoS?)"};
  }
  detail::dds::StatusCondition& condition = impl->reader->get_statuscondition();
  condition.set_enabled_statuses(detail::dds::StatusMask::data_available());
  impl->waitset.attach_condition(condition);
  core_->waitset.attach_condition(condition);
  return std::make_unique<Reader<T>>(std::move(impl));
}

const char* toString(WaitResult result) {
  switch (result) {
    case WaitResult::kData:
      return "data";
    case WaitResult::kTimeout:
      return "timeout";
    case WaitResult::kWoken:
      return "woken";
  }
  return "unknown";
}

template class Writer<protocol::AgentTrajectory>;
template class Writer<RawTrajectory>;
template class Writer<protocol::ClockTick>;
template class Writer<protocol::GroundTruth>;
template class Writer<protocol::ObstacleMap>;
template class Writer<protocol::Event>;
template class Writer<protocol::Command>;
template class Reader<protocol::AgentTrajectory>;
template class Reader<protocol::ClockTick>;
template class Reader<protocol::GroundTruth>;
template class Reader<protocol::ObstacleMap>;
template class Reader<protocol::Event>;
template class Reader<protocol::Command>;

template Result<std::unique_ptr<Writer<protocol::AgentTrajectory>>> Participant::createWriter();
template Result<std::unique_ptr<Writer<RawTrajectory>>> Participant::createWriter();
template Result<std::unique_ptr<Writer<protocol::ClockTick>>> Participant::createWriter();
template Result<std::unique_ptr<Writer<protocol::GroundTruth>>> Participant::createWriter();
template Result<std::unique_ptr<Writer<protocol::ObstacleMap>>> Participant::createWriter();
template Result<std::unique_ptr<Writer<protocol::Event>>> Participant::createWriter();
template Result<std::unique_ptr<Writer<protocol::Command>>> Participant::createWriter();
template Result<std::unique_ptr<Reader<protocol::AgentTrajectory>>> Participant::createReader();
template Result<std::unique_ptr<Reader<protocol::ClockTick>>> Participant::createReader();
template Result<std::unique_ptr<Reader<protocol::GroundTruth>>> Participant::createReader();
template Result<std::unique_ptr<Reader<protocol::ObstacleMap>>> Participant::createReader();
template Result<std::unique_ptr<Reader<protocol::Event>>> Participant::createReader();
template Result<std::unique_ptr<Reader<protocol::Command>>> Participant::createReader();

}  // namespace flip::transport
