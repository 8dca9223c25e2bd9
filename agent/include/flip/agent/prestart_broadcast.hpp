// When a waiting agent re-announces itself before the start (docs/runtime.md, "Start-up"). Each
// broadcast costs N - 1 deliveries, so a changed state (status, neighbours held, readers matched)
// goes out at most every N / 30 s (1..4 s) and an unchanged one every 5 s: at 120 agents,
// broadcasts every second were a fifth of all start-up datagrams (docs/dds.md). The state the
// world's ready barrier waits for (ready, every other agent held) goes out at once: it comes once
// per agent, and the gap would hold the whole swarm's start. Pure, wall time.
#pragma once

#include <cstddef>
#include <cstdint>

namespace flip::agent {

struct PreStartState {
  std::uint8_t status = 0;            // protocol::AgentStatus code
  std::size_t neighbours = 0;         // other agents whose trajectory it holds
  std::uint32_t matched_readers = 0;  // readers its trajectory writer matched
  bool complete = false;              // ready, holding every other agent: what the world awaits
  bool operator==(const PreStartState&) const = default;
};

class PreStartBroadcast {
 public:
  static constexpr double kRefreshS = 5.0;  // wall s between broadcasts of an unchanged state

  explicit PreStartBroadcast(int agents);

  // Whether to broadcast `state` at wall time `now_s`; records the broadcast when true. The
  // first call always broadcasts.
  bool due(const PreStartState& state, double now_s);
  double minGap() const { return min_gap_s_; }

 private:
  double min_gap_s_;
  double last_s_ = -1e300;
  PreStartState told_{0xff, 0, 0, false};
};

}  // namespace flip::agent
