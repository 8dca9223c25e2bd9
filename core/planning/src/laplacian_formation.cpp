// The Laplacian baselines' formation term: per-stamp graphs of the agents present, then
// weight * f with its exact gradient chained into the trajectory's coefficients and durations.
#include "flip/planning/laplacian_formation.hpp"

#include <algorithm>
#include <utility>

namespace flip::planning {

namespace {

// Below this many agents the normalized Laplacian says nothing about the shape (with 2 it is
// constant).
constexpr int kMinGraphAgents = 3;

// One agent of a stamp's graph: its slot and its column in the stamp's predictions (-1: own).
struct Member {
  int slot;
  int column;
  bool operator<(const Member& o) const { return slot < o.slot; }
};

// Leaves out the members without an edge of the mask to another member (their degree would be 0).
// Removing an isolated member changes no other member's degree, so one pass suffices.
void dropIsolated(const EdgeMask& mask, std::vector<Member>& members) {
  std::vector<Member> kept;
  kept.reserve(members.size());
  for (const Member& a : members) {
    bool linked = false;
    for (const Member& b : members) linked = linked || mask(a.slot, b.slot) != 0.0;
    if (linked) kept.push_back(a);
  }
  members = std::move(kept);
}

}  // namespace

int LaplacianFormation::graphFor(const LaplacianStampsSetup& setup, const std::vector<int>& slots) {
  for (std::size_t g = 0; g < graphs_.size(); ++g) {
    if (graphs_[g].slots == slots) return static_cast<int>(g);
  }
  const auto n = static_cast<Eigen::Index>(slots.size());
  Eigen::Matrix3Xd desired(3, n);
  for (Eigen::Index k = 0; k < n; ++k) desired.col(k) = setup.desired->col(slots[k]);
  Graph graph;
  graph.slots = slots;
  LaplacianStatus status = LaplacianStatus::kOk;
  if (setup.mask != nullptr) {
    EdgeMask sub(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) sub(i, j) = (*setup.mask)(slots[i], slots[j]);
    }
    status = graph.distance.setDesired(desired, sub);
  } else {
    status = graph.distance.setDesired(desired);
  }
  if (status != LaplacianStatus::kOk) return -1;
  graphs_.push_back(std::move(graph));
  return static_cast<int>(graphs_.size()) - 1;
}

LaplacianStampsSummary LaplacianFormation::prepare(const LaplacianStampsSetup& setup) {
  graphs_.clear();
  stamps_.clear();
  LaplacianStampsSummary summary;
  if (setup.desired == nullptr || setup.predicted == nullptr || setup.self_slot < 0 ||
      setup.self_slot >= setup.desired->cols()) {
    return summary;
  }
  const Eigen::Index formation = setup.desired->cols();
  if (setup.mask != nullptr &&
      (setup.mask->rows() != formation || setup.mask->cols() != formation)) {
    return summary;
  }
  std::vector<Member> members;
  std::vector<int> slots;
  double agents = 0.0, rejected = 0.0;
  for (const StampPositions& at : setup.predicted->stamps) {
    members.clear();
    const int present = static_cast<int>(at.slots.size());
    if (setup.consistency != nullptr && present >= kMinGraphAgents) {
      Eigen::Matrix3Xd desired(3, present);
      for (int k = 0; k < present; ++k) desired.col(k) = setup.desired->col(at.slots[k]);
      const ConsistentSet kept = maxConsistentSet(at.positions, desired, *setup.consistency);
      for (const int k : kept.members) members.push_back({at.slots[k], k});
      rejected += present - static_cast<int>(kept.members.size());
    } else {
      for (int k = 0; k < present; ++k) members.push_back({at.slots[k], k});
    }
    members.push_back({setup.self_slot, -1});
    std::sort(members.begin(), members.end());
    if (setup.mask != nullptr) dropIsolated(*setup.mask, members);
    const auto self =
        std::find_if(members.begin(), members.end(), [](const Member& m) { return m.column < 0; });
    if (self == members.end() || static_cast<int>(members.size()) < kMinGraphAgents) continue;
    slots.clear();
    for (const Member& m : members) slots.push_back(m.slot);
    const int graph = graphFor(setup, slots);
    if (graph < 0) continue;
    Stamp stamp;
    stamp.time = at.time;
    stamp.graph = graph;
    stamp.self_column = static_cast<int>(self - members.begin());
    stamp.positions.setZero(3, static_cast<Eigen::Index>(members.size()));
    for (std::size_t k = 0; k < members.size(); ++k) {
      if (members[k].column >= 0) stamp.positions.col(k) = at.positions.col(members[k].column);
    }
    stamps_.push_back(std::move(stamp));
    agents += static_cast<double>(members.size());
  }
  summary.stamps = static_cast<int>(stamps_.size());
  summary.mean_agents = summary.stamps > 0 ? agents / summary.stamps : 0.0;
  const auto all = setup.predicted->stamps.size();
  summary.mean_rejected = all > 0 ? rejected / static_cast<double>(all) : 0.0;
  return summary;
}

double LaplacianFormation::penalty(const TrajectoryView& traj, double weight, GradientSink grad) {
  if (weight == 0.0) return 0.0;
  double cost = 0.0;
  Eigen::Vector3d g;
  for (Stamp& stamp : stamps_) {
    const std::optional<StampPoint> at = locateStamp(traj, stamp.time);
    if (!at) continue;
    stamp.positions.col(stamp.self_column) = at->position;
    const LaplacianResult f = graphs_[static_cast<std::size_t>(stamp.graph)].distance.evaluateAgent(
        stamp.positions, stamp.self_column, &g);
    if (f.status != LaplacianStatus::kOk) continue;  // all agents coincide: no shape to keep
    cost += weight * f.value;
    addStampGradient(traj, *at, weight * g, grad);
  }
  return cost;
}

}  // namespace flip::planning
