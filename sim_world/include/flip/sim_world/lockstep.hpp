// The lockstep gate (docs/runtime.md, Clock): at every replanning instant t = k P the world holds
// the clock until every live, non-silent agent has published a trajectory with stamp >= t, or a
// wall-time limit passed (a hung agent must not freeze the run). Pure: wall time comes in.
#pragma once

#include <cstdint>
#include <vector>

namespace flip::sim_world {

struct LockstepParams {
  // s of sim time between replanning instants: the planner's replan_period_s (after the
  // scenario's overrides), so the world waits exactly when the agents plan.
  double replan_period_s = 1.0;
  // Wall seconds to wait for late agents at one instant before the clock goes on anyway.
  double max_wait_s = 5.0;
};

// One agent as the gate sees it.
struct GateAgent {
  bool awaited = false;  // live (up) and not silent or crashed: the gate waits for it
  double stamp = -1.0;   // s: stamp of its newest trajectory
};

enum class GateState {
  kOpen,      // not at an instant, or every awaited agent has replanned: advance
  kHolding,   // waiting for agents
  kTimedOut,  // max_wait_s passed: advance anyway (counted)
};
const char* toString(GateState state);

class LockstepGate {
 public:
  explicit LockstepGate(const LockstepParams& params) : params_(params) {}

  // The replanning instant k P that the tick at sim time `t` (ticks of `step` s) is the first tick
  // at or after, or NaN when it is none (agents replan at the first tick with t >= k P).
  double instantAt(double t, double step) const;
  // Starts holding for instant `instant` (sim s) at wall time `wall_now` (s, any monotonic origin).
  void arm(double instant, double wall_now);
  // kOpen once every awaited agent has stamp >= the instant (within a microsecond), kTimedOut
  // after max_wait_s; both disarm the gate. kOpen too when not armed.
  GateState poll(const std::vector<GateAgent>& agents, double wall_now);

  bool armed() const { return armed_; }
  uint64_t instants() const { return instants_; }   // instants held so far
  uint64_t timeouts() const { return timeouts_; }   // of those, released by the time limit
  uint32_t waitingFor() const { return waiting_; }  // awaited agents missing at the last poll
  double waitedTotal() const { return waited_s_; }  // wall s spent holding, all instants

 private:
  LockstepParams params_;
  bool armed_ = false;
  double instant_ = 0.0;
  double since_ = 0.0;
  uint64_t instants_ = 0;
  uint64_t timeouts_ = 0;
  uint32_t waiting_ = 0;
  double waited_s_ = 0.0;
};

}  // namespace flip::sim_world
