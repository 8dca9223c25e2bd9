// Emulated network transport: verdicts per datagram from the NetworkEmulator, immediate
// delivery on Fast DDS's receive thread, delayed delivery of a copy from a delay-queue thread.
#include "emulated_transport.hpp"

#include <algorithm>

#include "flip/transport/sender.hpp"

namespace flip::transport::detail {

namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

// Fast DDS's send advances the iterators it is given; the census reads the destinations first
// and hands the low-level transport this iterator over its copy (Fast DDS's interface has no
// virtual destructor; this one is never deleted through it).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
class VectorLocatorsIterator final : public frtps::LocatorsIterator {
 public:
  VectorLocatorsIterator(const std::vector<frtps::Locator_t>& locators, size_t at)
      : locators_(&locators), at_(at) {}
  frtps::LocatorsIterator& operator++() override {
    ++at_;
    return *this;
  }
  bool operator==(const frtps::LocatorsIterator& other) const override {
    return at_ == static_cast<const VectorLocatorsIterator&>(other).at_;
  }
  bool operator!=(const frtps::LocatorsIterator& other) const override { return !(*this == other); }
  const frtps::Locator_t& operator*() const override { return (*locators_)[at_]; }

 private:
  const std::vector<frtps::Locator_t>* locators_;
  size_t at_;
};
#pragma GCC diagnostic pop

}  // namespace

EmulatorHub::EmulatorHub(NetworkEmulation emulation, uint32_t self_index)
    : census(self_index), emulator_(std::move(emulation), self_index) {}

void EmulatorHub::setMetatrafficPorts(std::vector<uint32_t> ports) {
  std::lock_guard<std::mutex> lock(mutex_);
  metatraffic_ports_ = std::move(ports);
}

void EmulatorHub::setDiscoveryGates(std::chrono::milliseconds announcement_interval,
                                    std::chrono::milliseconds heartbeat_refresh,
                                    uint32_t first_port, uint32_t participant_gain) {
  std::lock_guard<std::mutex> lock(gate_mutex_);
  gate_ = AnnouncementGate(announcement_interval);
  gate_first_port_ = first_port;
  gate_participant_gain_ = std::max<uint32_t>(1, participant_gain);
  heartbeat_gate_.reset();
  if (heartbeat_refresh.count() > 0) {
    // One heartbeat still goes after the first ACKNACK: it ends a reader's preemptive ACKNACKs.
    heartbeat_gate_.emplace(heartbeat_refresh, 1);
  }
  announcement_gate_on_.store(announcement_interval.count() > 0, std::memory_order_relaxed);
  heartbeat_gate_on_.store(heartbeat_gate_.has_value(), std::memory_order_relaxed);
}

std::optional<EmulatorHub::GatedDatagram> EmulatorHub::gatedDatagram(const uint8_t* data,
                                                                    uint32_t size) const {
  GatedDatagram d;
  if (announcement_gate_on_.load(std::memory_order_relaxed)) {
    d.announcement = spdpAnnouncementHash(data, size);
    if (d.announcement) {
      return d;
    }
  }
  if (heartbeat_gate_on_.load(std::memory_order_relaxed)) {
    d.heartbeats = sedpHeartbeats(data, size);
    if (!d.heartbeats.empty()) {
      return d;
    }
  }
  return std::nullopt;
}

void EmulatorHub::gateDiscovery(const GatedDatagram& datagram,
                                std::vector<frtps::Locator_t>& destinations) {
  const std::optional<uint64_t>& announcement = datagram.announcement;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(gate_mutex_);
  auto suppress = [&](const frtps::Locator_t& l) {
    std::optional<uint32_t> peer;
    if (l.port >= gate_first_port_ && (l.port - gate_first_port_) % gate_participant_gain_ == 0) {
      peer = (l.port - gate_first_port_) / gate_participant_gain_;
    }
    if (!announcement) {
      if (!peer || !heartbeat_gate_) {
        return false;
      }
      bool needed = false;  // the datagram goes if any of its heartbeats is news to the peer
      for (const auto& [writer, last] : datagram.heartbeats) {
        needed = heartbeat_gate_->allow(*peer, writer, last, now) || needed;
      }
      return !needed;
    }
    const uint64_t key = (uint64_t{l.address[12]} << 56) | (uint64_t{l.address[13]} << 48) |
                         (uint64_t{l.address[14]} << 40) | (uint64_t{l.address[15]} << 32) |
                         l.port;
    return !gate_.allow(key, peer, *announcement, now);
  };
  destinations.erase(std::remove_if(destinations.begin(), destinations.end(), suppress),
                     destinations.end());
}

void EmulatorHub::noteArrival(const uint8_t* data, uint32_t size, const SenderId& sender) {
  const bool announcement = spdpAnnouncementHash(data, size).has_value();
  std::vector<std::pair<uint32_t, int64_t>> acks;
  if (!announcement && heartbeat_gate_on_.load(std::memory_order_relaxed)) {
    acks = sedpAckNacks(data, size);
  }
  std::lock_guard<std::mutex> lock(gate_mutex_);
  for (const auto& [writer, base] : acks) {
    if (heartbeat_gate_) {
      heartbeat_gate_->onAckNack(sender.index, sender.incarnation, writer, base);
    }
  }
  if (announcement) {
    gate_.announcementFrom(sender.index, sender.incarnation);
  } else {
    gate_.knownBy(sender.index, sender.incarnation);  // endpoint discovery or data: it has ours
  }
}

EmulatorHub::Admission EmulatorHub::decide(const uint8_t* data, uint32_t size, uint32_t local_port,
                                           std::chrono::steady_clock::time_point now) {
  std::optional<uint32_t> sender;
  const std::optional<SenderId> id = datagramSender(data, size);
  if (id) {
    sender = id->index;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const bool meta = std::find(metatraffic_ports_.begin(), metatraffic_ports_.end(), local_port) !=
                    metatraffic_ports_.end();
  const Channel channel = meta ? Channel::kMetatraffic : Channel::kUserData;
  const Verdict verdict = emulator_.onDatagram(sender, channel);
  Admission admission;
  admission.drop = verdict.drop;
  if (verdict.drop) {
    return admission;
  }
  if (id && gatesOn()) {
    noteArrival(data, size, *id);  // only what reaches Fast DDS: its ACKNACKs are the peer's word
  }
  admission.release = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(verdict.delay_s));
  if (verdict.keep_order) {
    const uint64_t link =
        (uint64_t{sender.value_or(kAnyParticipant)} << 1) | static_cast<uint64_t>(channel);
    auto& last = last_release_[link];
    admission.release = std::max(admission.release, last);
    last = admission.release;
  }
  admission.delay = admission.release > now;
  return admission;
}

void EmulatorHub::reset(NetworkEmulation emulation) {
  std::lock_guard<std::mutex> lock(mutex_);
  emulator_.reset(std::move(emulation));
  last_release_.clear();
}

NetworkCounters EmulatorHub::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  NetworkCounters counters = emulator_.counters();
  counters.queued = static_cast<uint64_t>(std::max<int64_t>(0, queued_.load()));
  {
    std::lock_guard<std::mutex> gate_lock(gate_mutex_);
    counters.announcements_suppressed = gate_.suppressed();
    counters.heartbeats_suppressed = heartbeat_gate_ ? heartbeat_gate_->suppressed() : 0;
  }
  return counters;
}

EmulatedTransportDescriptor::EmulatedTransportDescriptor(
    std::shared_ptr<rtps::TransportDescriptorInterface> low_level,
    std::shared_ptr<EmulatorHub> emulator_hub)
    : rtps::ChainingTransportDescriptor(std::move(low_level)), hub(std::move(emulator_hub)) {}

rtps::TransportInterface* EmulatedTransportDescriptor::create_transport() const {
  return new EmulatedTransport(*this);
}

EmulatedTransport::EmulatedTransport(const EmulatedTransportDescriptor& descriptor)
    : rtps::ChainingTransport(descriptor), descriptor_(descriptor), hub_(descriptor.hub) {}

EmulatedTransport::~EmulatedTransport() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    hub_->addQueued(-static_cast<int64_t>(queue_.size()));
    queue_ = {};
  }
  wake_.notify_all();
  if (thread_.joinable()) {
    thread_.join();
  }
}

bool EmulatedTransport::send(frtps::SenderResource* low_sender_resource,
                             const frtps::octet* send_buffer, uint32_t send_buffer_size,
                             frtps::LocatorsIterator* destination_locators_begin,
                             frtps::LocatorsIterator* destination_locators_end,
                             const std::chrono::steady_clock::time_point& timeout) {
  // Only discovery datagrams the gates act on (and every datagram under the census) pay for a
  // copy of their destinations; user data goes straight through.
  const std::optional<EmulatorHub::GatedDatagram> gated =
      hub_->gatedDatagram(send_buffer, send_buffer_size);
  if (gated || hub_->census.enabled()) {
    std::vector<frtps::Locator_t> destinations;
    for (frtps::LocatorsIterator& it = *destination_locators_begin;
         it != *destination_locators_end; ++it) {
      destinations.push_back(*it);
    }
    if (gated) {
      hub_->gateDiscovery(*gated, destinations);
      if (destinations.empty()) {
        return true;  // every copy suppressed: for Fast DDS the send succeeded
      }
    }
    hub_->census.onSend(send_buffer, send_buffer_size,
                        static_cast<uint32_t>(destinations.size()));
    VectorLocatorsIterator begin(destinations, 0);
    VectorLocatorsIterator end(destinations, destinations.size());
    return low_sender_resource->send(send_buffer, send_buffer_size, &begin, &end, timeout);
  }
  return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                   destination_locators_end, timeout);
}

void EmulatedTransport::receive(rtps::TransportReceiverInterface* next_receiver,
                                const frtps::octet* receive_buffer, uint32_t receive_buffer_size,
                                const frtps::Locator_t& local_locator,
                                const frtps::Locator_t& remote_locator) {
  hub_->census.onReceive(receive_buffer, receive_buffer_size);
  const EmulatorHub::Admission admission = hub_->decide(
      receive_buffer, receive_buffer_size, local_locator.port, std::chrono::steady_clock::now());
  if (admission.drop) {
    return;
  }
  if (!admission.delay) {
    next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator,
                                  remote_locator);
    return;
  }
  Pending pending;
  pending.release = admission.release;
  pending.receiver = next_receiver;
  pending.local = local_locator;
  pending.remote = remote_locator;
  pending.data.assign(receive_buffer, receive_buffer + receive_buffer_size);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) {
      return;
    }
    pending.order = next_order_++;
    queue_.push(std::move(pending));
    hub_->addQueued(1);
    if (!thread_.joinable()) {
      thread_ = std::thread([this] { deliverLoop(); });
    }
  }
  wake_.notify_one();
}

void EmulatedTransport::deliverLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (queue_.empty()) {
      wake_.wait(lock);
      continue;
    }
    const auto release = queue_.top().release;
    if (std::chrono::steady_clock::now() < release) {
      wake_.wait_until(lock, release);
      continue;
    }
    Pending pending = std::move(const_cast<Pending&>(queue_.top()));
    queue_.pop();
    hub_->addQueued(-1);
    delivering_ = true;
    delivering_local_ = pending.local;
    lock.unlock();
    pending.receiver->OnDataReceived(pending.data.data(),
                                     static_cast<uint32_t>(pending.data.size()), pending.local,
                                     pending.remote);
    lock.lock();
    delivering_ = false;
    idle_.notify_all();
  }
}

bool EmulatedTransport::CloseInputChannel(const frtps::Locator_t& locator) {
  const bool closed = low_level_transport_->CloseInputChannel(locator);
  std::unique_lock<std::mutex> lock(mutex_);
  std::vector<Pending> keep;
  size_t dropped = 0;
  while (!queue_.empty()) {
    Pending& top = const_cast<Pending&>(queue_.top());
    if (top.local == locator) {
      ++dropped;
    } else {
      keep.push_back(std::move(top));
    }
    queue_.pop();
  }
  for (Pending& p : keep) {
    queue_.push(std::move(p));
  }
  hub_->addQueued(-static_cast<int64_t>(dropped));
  idle_.wait(lock, [&] { return !delivering_ || !(delivering_local_ == locator); });
  return closed;
}

}  // namespace flip::transport::detail
