// The census layer: counts, then passes every datagram on unchanged.
#include "census_transport.hpp"

#include <utility>
#include <vector>

#include "locator_list.hpp"

namespace flip::transport::detail {

namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;

CensusTransportDescriptor::CensusTransportDescriptor(
    std::shared_ptr<rtps::TransportDescriptorInterface> low_level,
    std::shared_ptr<RtpsCensus> census_sink)
    : rtps::ChainingTransportDescriptor(std::move(low_level)), census(std::move(census_sink)) {}

rtps::TransportInterface* CensusTransportDescriptor::create_transport() const {
  return new CensusTransport(*this);
}

CensusTransport::CensusTransport(const CensusTransportDescriptor& descriptor)
    : rtps::ChainingTransport(descriptor), descriptor_(descriptor), census_(descriptor.census) {}

bool CensusTransport::send(frtps::SenderResource* low_sender_resource,
                           const frtps::octet* send_buffer, uint32_t send_buffer_size,
                           frtps::LocatorsIterator* destination_locators_begin,
                           frtps::LocatorsIterator* destination_locators_end,
                           const std::chrono::steady_clock::time_point& timeout) {
  const std::vector<frtps::Locator_t> destinations =
      collectLocators(destination_locators_begin, destination_locators_end);
  census_->onSend(send_buffer, send_buffer_size, static_cast<uint32_t>(destinations.size()));
  VectorLocatorsIterator begin(destinations, 0);
  VectorLocatorsIterator end(destinations, destinations.size());
  return low_sender_resource->send(send_buffer, send_buffer_size, &begin, &end, timeout);
}

void CensusTransport::receive(rtps::TransportReceiverInterface* next_receiver,
                              const frtps::octet* receive_buffer, uint32_t receive_buffer_size,
                              const frtps::Locator_t& local_locator,
                              const frtps::Locator_t& remote_locator) {
  census_->onReceive(receive_buffer, receive_buffer_size);
  next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
}

}  // namespace flip::transport::detail
