// The census layer: counts, then passes every datagram on unchanged.
#include "census_transport.hpp"

#include <vector>

#include "locator_list.hpp"

namespace flip::transport::detail {

namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;

bool CensusTransport::send(frtps::SenderResource* low_sender_resource,
                           const frtps::octet* send_buffer, uint32_t send_buffer_size,
                           frtps::LocatorsIterator* destination_locators_begin,
                           frtps::LocatorsIterator* destination_locators_end,
                           const std::chrono::steady_clock::time_point& timeout) {
  const std::vector<frtps::Locator_t> destinations =
      collectLocators(destination_locators_begin, destination_locators_end);
  state().onSend(send_buffer, send_buffer_size, static_cast<uint32_t>(destinations.size()));
  VectorLocatorsIterator begin(destinations, 0);
  VectorLocatorsIterator end(destinations, destinations.size());
  return low_sender_resource->send(send_buffer, send_buffer_size, &begin, &end, timeout);
}

void CensusTransport::receive(rtps::TransportReceiverInterface* next_receiver,
                              const frtps::octet* receive_buffer, uint32_t receive_buffer_size,
                              const frtps::Locator_t& local_locator,
                              const frtps::Locator_t& remote_locator) {
  state().onReceive(receive_buffer, receive_buffer_size);
  next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
}

}  // namespace flip::transport::detail
