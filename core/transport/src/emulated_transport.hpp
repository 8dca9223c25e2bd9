// The emulated network inside Fast DDS: a ChainingTransport layer over UDPv4 (or over the census
// layer) that runs every received datagram through the process's NetworkEmulator and delays
// datagrams on its own thread. Sends pass through untouched: impairment is on the receive side.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <thread>
#include <utility>
#include <vector>

#include "flip/protocol/link_model.hpp"
#include "flip/protocol/run_layout.hpp"
#include "flip/protocol/sender_id.hpp"
#include "transport_layer.hpp"

namespace flip::transport::detail {

// State shared by the participant (counters, reconfiguration) and its transport instances.
class EmulatorHub {
 public:
  // `senders` tells who sent a datagram; null = FLIP prefixes only (a plain run).
  EmulatorHub(protocol::NetworkEmulation emulation, uint32_t self_index,
              std::shared_ptr<const protocol::SenderDirectory> senders = nullptr);

  struct Admission {
    bool drop = false;
    bool delay = false;                             // hold until `release`
    std::chrono::steady_clock::time_point release;  // never before an earlier datagram of the link
  };                                                // when the link keeps order

  // Local ports on which metatraffic (discovery, heartbeats) arrives; the rest is user data.
  void setMetatrafficPorts(std::vector<uint32_t> ports);

  Admission decide(const uint8_t* data, uint32_t size, uint32_t local_port,
                   std::chrono::steady_clock::time_point now);
  void reset(protocol::NetworkEmulation emulation);
  void setSimTime(double now);
  void clockStarted();
  protocol::NetworkCounters counters() const;
  void addQueued(int64_t delta) { queued_.fetch_add(delta, std::memory_order_relaxed); }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const protocol::SenderDirectory> senders_;
  protocol::NetworkEmulator emulator_;
  std::vector<uint32_t> metatraffic_ports_;
  std::map<uint64_t, std::chrono::steady_clock::time_point> last_release_;  // per link and channel
  std::atomic<int64_t> queued_{0};
};

class EmulatedTransport final : public Layer<EmulatorHub> {
 public:
  using Layer::Layer;
  ~EmulatedTransport() override;

  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
            const eprosima::fastrtps::rtps::octet* send_buffer, uint32_t send_buffer_size,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override;

  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next_receiver,
               const eprosima::fastrtps::rtps::octet* receive_buffer, uint32_t receive_buffer_size,
               const eprosima::fastrtps::rtps::Locator_t& local_locator,
               const eprosima::fastrtps::rtps::Locator_t& remote_locator) override;

  // Closes the channel, then forgets its queued datagrams and waits for one being delivered, so
  // the delay thread never calls a receiver that Fast DDS is about to destroy.
  bool CloseInputChannel(const eprosima::fastrtps::rtps::Locator_t& locator) override;

 private:
  struct Pending {
    std::chrono::steady_clock::time_point release;
    uint64_t order = 0;
    eprosima::fastdds::rtps::TransportReceiverInterface* receiver = nullptr;
    eprosima::fastrtps::rtps::Locator_t local;
    eprosima::fastrtps::rtps::Locator_t remote;
    std::vector<eprosima::fastrtps::rtps::octet> data;
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.release != b.release ? a.release > b.release : a.order > b.order;
    }
  };

  void deliverLoop();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::priority_queue<Pending, std::vector<Pending>, Later> queue_;
  uint64_t next_order_ = 0;
  bool stop_ = false;
  bool delivering_ = false;
  eprosima::fastrtps::rtps::Locator_t delivering_local_;
  std::thread thread_;  // started on the first delayed datagram
};

}  // namespace flip::transport::detail
