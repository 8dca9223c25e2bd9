// The discovery gates as a transport layer (inserted only when a gate is on): the outermost layer,
// so it sees what Fast DDS sends before anything else and what reached Fast DDS after the emulated
// network (a dropped datagram tells the gates nothing).
#pragma once

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <memory>

#include "discovery_gates.hpp"

namespace flip::transport::detail {

struct GatedTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  GatedTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      std::shared_ptr<DiscoveryGates> gates);

  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<DiscoveryGates> gates;
};

class GatedTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit GatedTransport(const GatedTransportDescriptor& descriptor);

  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override {
    return &descriptor_;
  }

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

 private:
  GatedTransportDescriptor descriptor_;
  std::shared_ptr<DiscoveryGates> gates_;
};

}  // namespace flip::transport::detail
