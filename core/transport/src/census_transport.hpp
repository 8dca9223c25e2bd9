// The RTPS census as a transport layer (opt-in: only inserted when ParticipantConfig::census_dir
// is set): right above UDPv4, it counts every datagram sent (per destination) and every datagram
// received, before the emulated network decides about it.
#pragma once

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <memory>

#include "rtps_census.hpp"

namespace flip::transport::detail {

struct CensusTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  CensusTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      std::shared_ptr<RtpsCensus> census);

  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<RtpsCensus> census;
};

class CensusTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  explicit CensusTransport(const CensusTransportDescriptor& descriptor);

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

 private:
  CensusTransportDescriptor descriptor_;
  std::shared_ptr<RtpsCensus> census_;
};

}  // namespace flip::transport::detail
