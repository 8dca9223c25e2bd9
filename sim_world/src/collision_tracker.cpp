// Start and end events of contacts between agents and obstacles or other agents.
#include "flip/sim_world/collision_tracker.hpp"

#include <algorithm>

namespace flip::sim_world {

protocol::Event CollisionTracker::eventOf(const Key& key, const Open& open, double end_s,
                                          bool ended) {
  protocol::Event e;
  e.kind = static_cast<protocol::EventKind>(std::get<0>(key));
  e.agent_id = std::get<1>(key);
  e.other_id = std::get<2>(key);
  e.sim_time = open.start_s;
  e.end_time = end_s;
  e.position = open.position;
  e.value = open.deepest_m;
  e.detail = ended ? "end" : "start";
  return e;
}

void CollisionTracker::update(double now, const std::vector<Contact>& contacts,
                              std::vector<protocol::Event>& events) {
  ++generation_;
  for (const Contact& c : contacts) {
    const Key key{static_cast<uint8_t>(c.kind), c.agent, c.other};
    auto [it, inserted] = open_.try_emplace(key);
    Open& o = it->second;
    if (inserted) {
      o.start_s = now;
      o.deepest_m = c.penetration_m;
      o.position = c.position;
      if (c.kind == protocol::EventKind::kCollisionAgent) {
        ++counts_.agent;
      } else {
        ++counts_.obstacle;
      }
      events.push_back(eventOf(key, o, now, false));
    } else if (c.penetration_m > o.deepest_m) {
      o.deepest_m = c.penetration_m;
      o.position = c.position;
    }
    o.seen = generation_;
  }
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->second.seen == generation_) {
      ++it;
      continue;
    }
    events.push_back(eventOf(it->first, it->second, now, true));
    it = open_.erase(it);
  }
  listColliding();
}

void CollisionTracker::listColliding() {
  colliding_.clear();
  for (const auto& [key, o] : open_) {
    colliding_.push_back(std::get<1>(key));
    if (std::get<2>(key) != protocol::kNoAgent) {
      colliding_.push_back(std::get<2>(key));
    }
  }
  std::sort(colliding_.begin(), colliding_.end());
}

std::vector<OpenContact> CollisionTracker::openContacts() const {
  std::vector<OpenContact> out;
  for (const auto& [key, o] : open_) {
    out.push_back({static_cast<protocol::EventKind>(std::get<0>(key)), std::get<1>(key),
                   std::get<2>(key), o.start_s, o.deepest_m, o.position});
  }
  return out;
}

void CollisionTracker::restore(const std::vector<OpenContact>& open,
                               const CollisionCounts& counts) {
  open_.clear();
  for (const OpenContact& c : open) {
    Open& o = open_[Key{static_cast<uint8_t>(c.kind), c.agent, c.other}];
    o.start_s = c.start_s;
    o.deepest_m = c.deepest_m;
    o.position = c.position;
    o.seen = generation_;
  }
  counts_ = counts;
  listColliding();
}

void CollisionTracker::closeAll(double end_s, std::vector<protocol::Event>& events) {
  for (const auto& [key, o] : open_) {
    events.push_back(eventOf(key, o, end_s, true));
  }
  open_.clear();
  colliding_.clear();
}

bool CollisionTracker::colliding(uint32_t agent) const {
  return std::binary_search(colliding_.begin(), colliding_.end(), agent);
}

}  // namespace flip::sim_world
