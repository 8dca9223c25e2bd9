// The gates' layer: thins out discovery sends, tells the gates what arrived.
#include "gated_transport.hpp"

#include <algorithm>
#include <vector>

#include "flip/protocol/sender_id.hpp"
#include "locator_list.hpp"

namespace flip::transport::detail {

namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

uint32_t ipv4Of(const frtps::Locator_t& l) {
  return (uint32_t{l.address[12]} << 24) | (uint32_t{l.address[13]} << 16) |
         (uint32_t{l.address[14]} << 8) | uint32_t{l.address[15]};
}

}  // namespace

bool GatedTransport::send(frtps::SenderResource* low_sender_resource,
                          const frtps::octet* send_buffer, uint32_t send_buffer_size,
                          frtps::LocatorsIterator* destination_locators_begin,
                          frtps::LocatorsIterator* destination_locators_end,
                          const std::chrono::steady_clock::time_point& timeout) {
  const std::optional<DiscoveryGates::Outgoing> gated =
      state().classify(send_buffer, send_buffer_size);
  if (!gated && !state().tracksData()) {
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }
  std::vector<frtps::Locator_t> destinations =
      collectLocators(destination_locators_begin, destination_locators_end);
  const auto now = std::chrono::steady_clock::now();
  if (gated) {
    auto suppressed = [&](const frtps::Locator_t& l) {
      return !state().allow(*gated, ipv4Of(l), l.port, now);
    };
    destinations.erase(std::remove_if(destinations.begin(), destinations.end(), suppressed),
                       destinations.end());
    if (destinations.empty()) {
      return true;
    }
  }
  if (!gated || !gated->announcement) {
    std::vector<std::pair<uint32_t, uint32_t>> to;
    to.reserve(destinations.size());
    for (const frtps::Locator_t& l : destinations) to.emplace_back(ipv4Of(l), l.port);
    state().sentTo(to, now);
  }
  VectorLocatorsIterator begin(destinations, 0);
  VectorLocatorsIterator end(destinations, destinations.size());
  return low_sender_resource->send(send_buffer, send_buffer_size, &begin, &end, timeout);
}

void GatedTransport::receive(rtps::TransportReceiverInterface* next_receiver,
                             const frtps::octet* receive_buffer, uint32_t receive_buffer_size,
                             const frtps::Locator_t& local_locator,
                             const frtps::Locator_t& remote_locator) {
  if (const std::optional<protocol::SenderId> sender =
          state().senderOf(receive_buffer, receive_buffer_size)) {
    state().onArrival(receive_buffer, receive_buffer_size, sender->index, sender->incarnation,
                      std::chrono::steady_clock::now());
  }
  next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator, remote_locator);
}

}  // namespace flip::transport::detail
