// FCL sphere-versus-octree queries (with FCL 0.7's quirks handled here) and the agent-pair sweep.
#include "flip/world/collision.hpp"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace flip::world {
namespace {

constexpr double kFirstReach = 0.25;       // m, the first clearance search radius
constexpr double kLastGrowingReach = 8.0;  // m; beyond it, one search up to the cap

bool radiusValid(double r) { return std::isfinite(r) && r > 0.0; }

fcl::CollisionObjectd sphereObject(const Eigen::Vector3d& center, double radius) {
  fcl::CollisionObjectd object(std::make_shared<fcl::Sphered>(radius));
  object.setTranslation(center);
  object.computeAABB();
  return object;
}

}  // namespace

struct CollisionWorld::Impl {
  std::shared_ptr<const octomap::OcTree> tree;
  std::unique_ptr<fcl::CollisionObjectd> octree_object;  // null when there is nothing to hit

  bool collides(const fcl::CollisionObjectd& sphere) const {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&sphere, octree_object.get(), request, result);
    return result.isCollision();
  }

  double penetration(const fcl::CollisionObjectd& sphere) const {
    fcl::CollisionRequestd request(1, true);
    fcl::CollisionResultd result;
    fcl::collide(&sphere, octree_object.get(), request, result);
    double depth = 0.0;
    for (std::size_t i = 0; i < result.numContacts(); ++i) {
      depth = std::max(depth, result.getContact(i).penetration_depth);
    }
    return depth;
  }

  // One distance query that only looks at obstacles closer than `cap` (infinite: everything).
  // FCL's octree traversal visits children in a fixed order and prunes only nodes farther than
  // the best distance so far; a DistanceResult constructed with the cap prunes beyond it at once.
  fcl::DistanceResultd distanceWithin(const fcl::CollisionObjectd& sphere, double cap) const {
    fcl::DistanceRequestd request(true);
    request.gjk_solver_type = fcl::GST_INDEP;  // closed-form sphere-box distance per leaf
    fcl::DistanceResultd result(std::isfinite(cap) ? cap : std::numeric_limits<double>::max());
    fcl::distance(&sphere, octree_object.get(), request, result);
    return result;
  }

  SphereClearance clearance(const Eigen::Vector3d& center, double radius, double cap) const {
    SphereClearance out;
    if (octree_object == nullptr) return out;
    const fcl::CollisionObjectd sphere = sphereObject(center, radius);
    // Growing reach (0.25, 0.5, 1, ... m up to the cap): a near obstacle is found by a small,
    // cheap search. With the 2 m cap this is 4-6x cheaper than one plain query in a forest
    // (docs/world.md).
    fcl::DistanceResultd result;
    for (double reach = std::min(kFirstReach, cap);;) {
      result = distanceWithin(sphere, reach);
      if (result.o1 != nullptr || result.o2 != nullptr || reach >= cap) break;
      reach = reach >= kLastGrowingReach ? cap : std::min(2.0 * reach, cap);
    }
    if (result.o1 == nullptr && result.o2 == nullptr) {  // nothing within the cap
      out.clearance_m = cap;
      out.beyond_cap = true;
      return out;
    }
    // FCL 0.7 reports -1 for intersecting objects (no signed distance): ask collide for the depth.
    if (result.min_distance <= 0.0 && collides(sphere)) {
      out.colliding = true;
      out.clearance_m = -penetration(sphere);
      return out;
    }
    out.clearance_m = std::max(0.0, result.min_distance);
    // The nearest points come back swapped for shape-versus-octree; tell them apart geometrically:
    // the sphere's point lies at distance `radius` from the centre.
    const Eigen::Vector3d a = result.nearest_points[0];
    const Eigen::Vector3d b = result.nearest_points[1];
    const bool a_on_sphere =
        std::abs((a - center).norm() - radius) <= std::abs((b - center).norm() - radius);
    out.sphere_point = a_on_sphere ? a : b;
    out.obstacle_point = a_on_sphere ? b : a;
    return out;
  }
};

const char* toString(CollisionStatus status) {
  switch (status) {
    case CollisionStatus::kOk:
      return "ok";
    case CollisionStatus::kInvalidParams:
      return "invalid_params";
    case CollisionStatus::kSkippedNonFinite:
      return "skipped_non_finite";
  }
  return "unknown";
}

AgentPairCheck checkAgentPairs(const std::vector<Eigen::Vector3d>& positions, double radius_m) {
  AgentPairCheck out;
  std::vector<int> order;
  order.reserve(positions.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite()) continue;
    order.push_back(static_cast<int>(i));
    lo = lo.cwiseMin(positions[i]);
    hi = hi.cwiseMax(positions[i]);
  }
  if (order.size() < 2 || !radiusValid(radius_m)) return out;
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return positions[a][axis] < positions[b][axis] ||
           (positions[a][axis] == positions[b][axis] && a < b);
  });

  const double contact = 2.0 * radius_m;
  double best = std::numeric_limits<double>::infinity();  // closest centre distance so far
  for (std::size_t s = 0; s < order.size(); ++s) {
    const Eigen::Vector3d& p = positions[order[s]];
    for (std::size_t t = s + 1; t < order.size(); ++t) {
      const Eigen::Vector3d& q = positions[order[t]];
      // Sorted along `axis`: no later agent can overlap or beat the closest pair.
      if (q[axis] - p[axis] >= std::max(contact, best)) break;
      const double d = (q - p).norm();
      const AgentPair pair{std::min(order[s], order[t]), std::max(order[s], order[t]), d - contact};
      if (d < best) {
        best = d;
        out.closest = pair;
      }
      if (d < contact) out.colliding.push_back(pair);
    }
  }
  std::sort(out.colliding.begin(), out.colliding.end(), [](const AgentPair& a, const AgentPair& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  return out;
}

CollisionWorld::CollisionWorld(std::shared_ptr<const octomap::OcTree> tree)
    : impl_(std::make_unique<Impl>()) {
  impl_->tree = std::move(tree);
  if (impl_->tree != nullptr && impl_->tree->getRoot() != nullptr) {
    auto geometry = std::make_shared<fcl::OcTree<double>>(impl_->tree);
    impl_->octree_object = std::make_unique<fcl::CollisionObjectd>(geometry);
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

bool CollisionWorld::hasObstacles() const { return impl_->octree_object != nullptr; }

bool CollisionWorld::sphereCollides(const Eigen::Vector3d& center, double radius_m) const {
  if (!center.allFinite() || !radiusValid(radius_m) || impl_->octree_object == nullptr) {
    return false;
  }
  return impl_->collides(sphereObject(center, radius_m));
}

SphereClearance CollisionWorld::sphereClearance(const Eigen::Vector3d& center, double radius_m,
                                                double max_clearance_m) const {
  if (!center.allFinite() || !radiusValid(radius_m) || std::isnan(max_clearance_m) ||
      max_clearance_m <= 0.0) {
    SphereClearance out;
    out.clearance_m = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  return impl_->clearance(center, radius_m, max_clearance_m);
}

SwarmCheck CollisionWorld::checkSwarm(const std::vector<Eigen::Vector3d>& positions,
                                      const SwarmCheckParams& params) const {
  SwarmCheck out;
  if (!radiusValid(params.agent_radius_m) || std::isnan(params.max_clearance_m) ||
      params.max_clearance_m <= 0.0) {
    out.status = CollisionStatus::kInvalidParams;
    return out;
  }
  const AgentPairCheck pairs = checkAgentPairs(positions, params.agent_radius_m);
  out.colliding_pairs = pairs.colliding;
  out.closest_pair = pairs.closest;
  out.obstacle_clearance_m.assign(positions.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const int agent = static_cast<int>(i);
    if (!positions[i].allFinite()) {
      out.obstacle_clearance_m[i] = std::numeric_limits<double>::quiet_NaN();
      ++out.skipped_agents;
      continue;
    }
    bool colliding = false;
    if (params.compute_clearance) {
      const SphereClearance c =
          impl_->clearance(positions[i], params.agent_radius_m, params.max_clearance_m);
      colliding = c.colliding;
      out.obstacle_clearance_m[i] = c.clearance_m;
      if (c.clearance_m < out.min_obstacle_clearance_m) {
        out.min_obstacle_clearance_m = c.clearance_m;
        out.min_clearance_agent = agent;
      }
    } else {
      colliding = sphereCollides(positions[i], params.agent_radius_m);
    }
    if (colliding) out.obstacle_collisions.push_back(agent);
  }
  if (out.skipped_agents > 0) out.status = CollisionStatus::kSkippedNonFinite;
  return out;
}

}  // namespace flip::world
