// The RTPS census as a transport layer (opt-in: only stacked when ParticipantConfig::census_dir
// is set): right above UDPv4, it counts every datagram sent (per destination) and every datagram
// received, before the emulated network decides about it.
#pragma once

#include "rtps_census.hpp"
#include "transport_layer.hpp"

namespace flip::transport::detail {

class CensusTransport final : public Layer<RtpsCensus> {
 public:
  using Layer::Layer;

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
