// The split of a run's participants over its hosts.
#include "flip/protocol/host_layout.hpp"

#include <algorithm>
#include <utility>

namespace flip::protocol {

HostLayout::HostLayout(uint32_t agent_count, uint32_t participant_count,
                       std::vector<std::string> hosts)
    : agent_count_(agent_count),
      participant_count_(std::max(participant_count, agent_count)),
      hosts_(std::move(hosts)) {
  if (hosts_.empty()) hosts_.emplace_back("127.0.0.1");
}

uint32_t HostLayout::firstAgent(uint32_t part) const {
  const uint64_t parts = hosts_.size();
  const uint64_t p = std::min<uint64_t>(part, parts);
  const uint64_t n = agent_count_;
  // Part p starts after p * (n / parts) agents plus one for each earlier part of the remainder.
  return static_cast<uint32_t>(p * (n / parts) + std::min<uint64_t>(p, n % parts));
}

uint32_t HostLayout::partOf(uint32_t index) const {
  if (index >= agent_count_) return 0;
  uint32_t part = 0;
  while (part + 1 < partCount() && index >= firstAgent(part + 1)) ++part;
  return part;
}

uint32_t HostLayout::slotOf(uint32_t index) const {
  if (index >= agent_count_) {
    return agentsOf(0) + (index - agent_count_);  // world, recorder, tools after part 0's agents
  }
  return index - firstAgent(partOf(index));
}

uint32_t HostLayout::slotsOf(uint32_t part) const {
  const uint32_t services = participant_count_ - agent_count_;
  return agentsOf(part) + (part == 0 ? services : 0);
}

}  // namespace flip::protocol
