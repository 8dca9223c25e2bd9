// The discovery gates as a transport layer (only stacked when a gate is on): the top layer, so it
// sees what Fast DDS sends before anything else and what reached Fast DDS after the emulated
// network (a dropped datagram tells the gates nothing).
#pragma once

#include "discovery_gates.hpp"
#include "transport_layer.hpp"

namespace flip::transport::detail {

class GatedTransport final : public Layer<DiscoveryGates> {
 public:
  using Layer::Layer;

  // Discovery datagrams the gates act on lose the destinations that need no copy (all of them:
  // the send succeeded for Fast DDS); everything else goes through untouched.
  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource,
            const eprosima::fastrtps::rtps::octet* send_buffer, uint32_t send_buffer_size,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_begin,
            eprosima::fastrtps::rtps::LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override;

  void receive(eprosima::fastdds::rtps::TransportReceiverInterface* next_receiver,
               const eprosima::fastrtps::rtps::octet* receive_buffer, uint32_t receive_buffer_size,
               const eprosima::fastrtps::rtps::Locator_t& local_locator,
               const eprosima::fastrtps::rtps::Locator_t& remote_locator) override;
};

}  // namespace flip::transport::detail
