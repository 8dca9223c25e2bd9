// Emulated network transport: verdicts per datagram from the NetworkEmulator, immediate
// delivery on Fast DDS's receive thread, delayed delivery of a copy from a delay-queue thread.
#include "emulated_transport.hpp"

#include <algorithm>

#include "flip/protocol/run_layout.hpp"
#include "flip/protocol/sender_id.hpp"

namespace flip::transport::detail {

namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;

EmulatorHub::EmulatorHub(protocol::NetworkEmulation emulation, uint32_t self_index,
                         std::shared_ptr<const protocol::SenderDirectory> senders)
    : senders_(senders ? std::move(senders) : std::make_shared<protocol::SenderDirectory>()),
      emulator_(std::move(emulation), self_index) {}

void EmulatorHub::setMetatrafficPorts(std::vector<uint32_t> ports) {
  std::lock_guard<std::mutex> lock(mutex_);
  metatraffic_ports_ = std::move(ports);
}

EmulatorHub::Admission EmulatorHub::decide(const uint8_t* data, uint32_t size, uint32_t local_port,
                                           std::chrono::steady_clock::time_point now) {
  std::optional<uint32_t> sender;
  const std::optional<protocol::SenderId> id = senders_->datagramSender(data, size);
  if (id) {
    sender = id->index;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const bool meta = std::find(metatraffic_ports_.begin(), metatraffic_ports_.end(), local_port) !=
                    metatraffic_ports_.end();
  const protocol::Channel channel =
      meta ? protocol::Channel::kMetatraffic : protocol::Channel::kUserData;
  const protocol::Verdict verdict = emulator_.onDatagram(sender, channel);
  Admission admission;
  admission.drop = verdict.drop;
  if (verdict.drop) {
    return admission;
  }
  admission.release = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(verdict.delay_s));
  if (verdict.keep_order) {
    const uint64_t link = (uint64_t{sender.value_or(protocol::kAnyParticipant)} << 1) |
                          static_cast<uint64_t>(channel);
    auto& last = last_release_[link];
    admission.release = std::max(admission.release, last);
    last = admission.release;
  }
  admission.delay = admission.release > now;
  return admission;
}

void EmulatorHub::setSimTime(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  emulator_.setSimTime(now);
}

void EmulatorHub::clockStarted() {
  std::lock_guard<std::mutex> lock(mutex_);
  emulator_.clockStarted();
}

void EmulatorHub::reset(protocol::NetworkEmulation emulation) {
  std::lock_guard<std::mutex> lock(mutex_);
  emulator_.reset(std::move(emulation));
  last_release_.clear();
}

protocol::NetworkCounters EmulatorHub::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  protocol::NetworkCounters counters = emulator_.counters();
  counters.queued = static_cast<uint64_t>(std::max<int64_t>(0, queued_.load()));
  return counters;
}

EmulatedTransport::~EmulatedTransport() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    state().addQueued(-static_cast<int64_t>(queue_.size()));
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
  return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                   destination_locators_end, timeout);
}

void EmulatedTransport::receive(rtps::TransportReceiverInterface* next_receiver,
                                const frtps::octet* receive_buffer, uint32_t receive_buffer_size,
                                const frtps::Locator_t& local_locator,
                                const frtps::Locator_t& remote_locator) {
  const EmulatorHub::Admission admission = state().decide(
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
    state().addQueued(1);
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
    state().addQueued(-1);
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
  state().addQueued(-static_cast<int64_t>(dropped));
  idle_.wait(lock, [&] { return !delivering_ || !(delivering_local_ == locator); });
  return closed;
}

}  // namespace flip::transport::detail
