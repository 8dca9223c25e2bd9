// The emulated network inside Fast DDS: a ChainingTransport decorator over UDPv4 that runs every
// received datagram through the process's NetworkEmulator and delays datagrams on its own thread.
#pragma once

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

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

#include "flip/transport/link_model.hpp"
#include "flip/transport/sender.hpp"
#include "announcement_gate.hpp"
#include "heartbeat_gate.hpp"
#include "rtps_census.hpp"

namespace flip::transport::detail {

// State shared by the participant (counters, reconfiguration) and its transport instances.
class EmulatorHub {
 public:
  EmulatorHub(NetworkEmulation emulation, uint32_t self_index);

  struct Admission {
    bool drop = false;
    bool delay = false;                             // hold until `release`
    std::chrono::steady_clock::time_point release;  // never before an earlier datagram of the link
  };                                                // when the link keeps order

  // Local ports on which metatraffic (discovery, heartbeats) arrives; the rest is user data.
  void setMetatrafficPorts(std::vector<uint32_t> ports);
  // The discovery gates (off until set; a zero interval keeps one off): the announcement gate
  // and the heartbeat gate, for peers whose metatraffic ports are
  // first_port + participant_gain * index.
  void setDiscoveryGates(std::chrono::milliseconds announcement_interval,
                         std::chrono::milliseconds heartbeat_refresh, uint32_t first_port,
                         uint32_t participant_gain);
  // What a datagram to send is to the gates that are on: an SPDP announcement (its hash) or SEDP
  // heartbeats (writer, last sequence number); nullopt for anything else, user data included.
  struct GatedDatagram {
    std::optional<uint64_t> announcement;
    std::vector<std::pair<uint32_t, int64_t>> heartbeats;
  };
  std::optional<GatedDatagram> gatedDatagram(const uint8_t* data, uint32_t size) const;
  // Removes the destinations such a datagram need not go to: a repeated announcement, or
  // heartbeats the peer already answered.
  void gateDiscovery(const GatedDatagram& datagram,
                     std::vector<eprosima::fastrtps::rtps::Locator_t>& destinations);

  Admission decide(const uint8_t* data, uint32_t size, uint32_t local_port,
                   std::chrono::steady_clock::time_point now);
  void reset(NetworkEmulation emulation);
  NetworkCounters counters() const;
  void addQueued(int64_t delta) { queued_.fetch_add(delta, std::memory_order_relaxed); }

  RtpsCensus census;  // off unless FLIP_DDS_CENSUS is set

 private:
  mutable std::mutex mutex_;
  NetworkEmulator emulator_;
  std::vector<uint32_t> metatraffic_ports_;
  std::map<uint64_t, std::chrono::steady_clock::time_point> last_release_;  // per link and channel
  bool gatesOn() const {
    return announcement_gate_on_.load(std::memory_order_relaxed) ||
           heartbeat_gate_on_.load(std::memory_order_relaxed);
  }
  // Whether each gate acts, read without gate_mutex_ on every datagram.
  std::atomic<bool> announcement_gate_on_{false};
  std::atomic<bool> heartbeat_gate_on_{false};
  mutable std::mutex gate_mutex_;
  AnnouncementGate gate_{std::chrono::milliseconds(0)};
  std::optional<HeartbeatGate> heartbeat_gate_;  // off when its refresh is 0
  void noteArrival(const uint8_t* data, uint32_t size, const SenderId& sender);
  uint32_t gate_first_port_ = 0;
  uint32_t gate_participant_gain_ = 2;
  std::atomic<int64_t> queued_{0};
};

struct EmulatedTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  EmulatedTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      std::shared_ptr<EmulatorHub> emulator_hub);

  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<EmulatorHub> hub;
};

class EmulatedTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit EmulatedTransport(const EmulatedTransportDescriptor& descriptor);
  ~EmulatedTransport() override;

  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override {
    return &descriptor_;
  }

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

  EmulatedTransportDescriptor descriptor_;
  std::shared_ptr<EmulatorHub> hub_;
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
