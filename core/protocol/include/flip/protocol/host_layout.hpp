// Where each participant of a run lives when the run spans hosts: agents split into one
// contiguous block per host ("part"), the world, the recorder and the tools on the first part.
// Each host numbers its own participants from 0, so its ports (the participant id's) stay inside
// one domain's range whatever the run's size. Every process derives the same table.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "flip/protocol/run_layout.hpp"

namespace flip::protocol {

class HostLayout {
 public:
  // `participant_count` indices, the first `agent_count` of them agents (RunLayout); `hosts`: the
  // IPv4 address of each part's host, in part order; empty is one host on loopback.
  HostLayout(uint32_t agent_count, uint32_t participant_count, std::vector<std::string> hosts);
  HostLayout(const RunLayout& run, std::vector<std::string> hosts)
      : HostLayout(run.agent_count, run.participantCount(), std::move(hosts)) {}

  uint32_t partCount() const { return static_cast<uint32_t>(hosts_.size()); }
  // Agents [firstAgent(p), firstAgent(p + 1)) fly on part p (0-based): an even split, earlier
  // parts one agent more when it does not divide.
  uint32_t firstAgent(uint32_t part) const;
  uint32_t agentsOf(uint32_t part) const { return firstAgent(part + 1) - firstAgent(part); }
  // The part of participant `index` (agents by their block, everything else part 0).
  uint32_t partOf(uint32_t index) const;
  // Its participant id on its host (the id that sets its ports).
  uint32_t slotOf(uint32_t index) const;
  // Participants on part p's host (the highest slot + 1).
  uint32_t slotsOf(uint32_t part) const;
  const std::string& addressOf(uint32_t index) const { return hosts_[partOf(index)]; }
  const std::string& hostOf(uint32_t part) const { return hosts_[part]; }
  const std::vector<std::string>& hosts() const { return hosts_; }
  uint32_t participantCount() const { return participant_count_; }
  bool singleHost() const { return hosts_.size() == 1; }

 private:
  uint32_t agent_count_;
  uint32_t participant_count_;  // at least agent_count_
  std::vector<std::string> hosts_;
};

}  // namespace flip::protocol
