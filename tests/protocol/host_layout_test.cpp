// The split of a run's participants over hosts: blocks, slots, addresses.
#include "flip/protocol/host_layout.hpp"

#include <gtest/gtest.h>

#include <set>
#include <utility>

namespace flip::protocol {
namespace {

HostLayout layoutOf(uint32_t agents, std::vector<std::string> hosts) {
  return HostLayout(RunLayout{agents, 1}, std::move(hosts));
}

TEST(HostLayout, NoHostsIsOneHostOnLoopbackWithSlotsEqualToIndices) {
  const HostLayout l = layoutOf(20, {});
  ASSERT_EQ(l.partCount(), 1u);
  EXPECT_TRUE(l.singleHost());
  for (uint32_t i = 0; i < l.participantCount(); ++i) {
    EXPECT_EQ(l.partOf(i), 0u);
    EXPECT_EQ(l.slotOf(i), i);
    EXPECT_EQ(l.addressOf(i), "127.0.0.1");
  }
  EXPECT_EQ(l.slotsOf(0), 23u);
}

TEST(HostLayout, AgentsSplitIntoContiguousBlocksWithTheRemainderOnTheFirstParts) {
  const HostLayout l = layoutOf(22, {"10.0.0.1", "10.0.0.2", "10.0.0.3"});
  EXPECT_EQ(l.firstAgent(0), 0u);
  EXPECT_EQ(l.firstAgent(1), 8u);
  EXPECT_EQ(l.firstAgent(2), 15u);
  EXPECT_EQ(l.firstAgent(3), 22u);
  EXPECT_EQ(l.agentsOf(0), 8u);
  EXPECT_EQ(l.agentsOf(2), 7u);
  EXPECT_EQ(l.partOf(7), 0u);
  EXPECT_EQ(l.partOf(8), 1u);
  EXPECT_EQ(l.partOf(21), 2u);
  EXPECT_EQ(l.slotOf(8), 0u);
  EXPECT_EQ(l.slotOf(21), 6u);
  EXPECT_EQ(l.addressOf(16), "10.0.0.3");
}

TEST(HostLayout, ServicesLiveOnTheFirstHostAfterItsAgents) {
  const HostLayout l = layoutOf(21, {"10.0.0.1", "10.0.0.2", "10.0.0.3"});
  const RunLayout run{21, 1};
  EXPECT_EQ(l.partOf(run.worldIndex()), 0u);
  EXPECT_EQ(l.slotOf(run.worldIndex()), 7u);
  EXPECT_EQ(l.slotOf(run.recorderIndex()), 8u);
  EXPECT_EQ(l.slotOf(run.toolIndex(0)), 9u);
  EXPECT_EQ(l.slotsOf(0), 10u);
  EXPECT_EQ(l.slotsOf(1), 7u);
}

TEST(HostLayout, EveryHostsSlotsAreDistinctAndDense) {
  const HostLayout l = layoutOf(500, {"10.0.0.1", "10.0.0.2", "10.0.0.3"});
  std::vector<std::set<uint32_t>> slots(3);
  for (uint32_t i = 0; i < l.participantCount(); ++i) {
    EXPECT_TRUE(slots[l.partOf(i)].insert(l.slotOf(i)).second) << "index " << i;
  }
  for (uint32_t p = 0; p < 3; ++p) {
    ASSERT_EQ(slots[p].size(), l.slotsOf(p));
    EXPECT_EQ(*slots[p].rbegin(), l.slotsOf(p) - 1);  // 0..slots-1: no gap
    EXPECT_LE(l.slotsOf(p), 245u);                    // a 500-agent run fits one domain per host
  }
}

TEST(HostLayout, MoreHostsThanAgentsLeavesLaterPartsEmpty) {
  const HostLayout l = layoutOf(2, {"10.0.0.1", "10.0.0.2", "10.0.0.3"});
  EXPECT_EQ(l.agentsOf(0), 1u);
  EXPECT_EQ(l.agentsOf(1), 1u);
  EXPECT_EQ(l.agentsOf(2), 0u);
  EXPECT_EQ(l.partOf(1), 1u);
}

}  // namespace
}  // namespace flip::protocol
