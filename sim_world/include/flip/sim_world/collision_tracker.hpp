// Collision bookkeeping (docs/runtime.md, World): the contacts found at each tick become one event
// when a contact starts (end_time = start) and a second one, with the real end time and the
// deepest penetration, when it ends.
#pragma once

#include "flip/protocol/messages.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

namespace flip::sim_world {

// One contact seen at one tick.
struct Contact {
  protocol::EventKind kind = protocol::EventKind::kCollisionObstacle;  // or kCollisionAgent
  uint32_t agent = 0;
  uint32_t other = protocol::kNoAgent;  // kCollisionAgent: the second agent (agent < other)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m: the agent (the midpoint for pairs)
  double penetration_m = 0.0;                          // m, >= 0
};

struct CollisionCounts {
  uint64_t obstacle = 0;  // obstacle contacts started
  uint64_t agent = 0;     // agent-agent contacts started
};

// A contact that has started and not ended (what a restarted world takes up).
struct OpenContact {
  protocol::EventKind kind = protocol::EventKind::kCollisionObstacle;
  uint32_t agent = 0;
  uint32_t other = protocol::kNoAgent;
  double start_s = 0.0;
  double deepest_m = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

class CollisionTracker {
 public:
  // `contacts`: every contact of the tick at `now` (any order, no duplicates). Appends a start
  // event (sim_time = end_time = now, value = penetration) for each new one and an end event
  // (sim_time = its start, end_time = now, the first tick without it; value = the deepest
  // penetration, position where it was deepest) for each that is gone.
  void update(double now, const std::vector<Contact>& contacts,
              std::vector<protocol::Event>& events);
  // Ends every open contact with end_time `end_s` (the run is over; pass the time of the tick
  // that would have come next, so even a contact of the last tick has end_time > sim_time).
  void closeAll(double end_s, std::vector<protocol::Event>& events);

  // The open contacts and counts, and the same back: a restarted world's contact that is still
  // there is not a new one, and one that ended while no world looked ends at its first tick.
  std::vector<OpenContact> openContacts() const;
  void restore(const std::vector<OpenContact>& open, const CollisionCounts& counts);

  bool colliding(uint32_t agent) const;  // in an open contact (after the last update)
  size_t open() const { return open_.size(); }
  const CollisionCounts& counts() const { return counts_; }

 private:
  using Key = std::tuple<uint8_t, uint32_t, uint32_t>;
  struct Open {
    double start_s = 0.0;
    double deepest_m = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    uint64_t seen = 0;  // update() generation that last saw it
  };
  static protocol::Event eventOf(const Key& key, const Open& open, double end_s, bool ended);
  void listColliding();

  std::map<Key, Open> open_;
  std::vector<uint32_t> colliding_;  // per agent: open contacts
  uint64_t generation_ = 0;
  CollisionCounts counts_;
};

}  // namespace flip::sim_world
