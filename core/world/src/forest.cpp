// Seeded random forest and the rasterizer that turns obstacles into occupied OctoMap leaves.
#include "flip/world/forest.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace flip::world {
namespace {

constexpr double kTwoPi = 6.283185307179586;

bool finiteRange(double lo, double hi) {
  return std::isfinite(lo) && std::isfinite(hi) && lo <= hi;
}

bool paramsValid(const ForestParams& p) {
  const bool ranges = finiteRange(p.radius_min_m, p.radius_max_m) && p.radius_min_m > 0.0 &&
                      finiteRange(p.height_min_m, p.height_max_m) && p.height_min_m > 0.0 &&
                      finiteRange(p.ring_radius_min_m, p.ring_radius_max_m) &&
                      p.ring_radius_min_m > 0.0 &&
                      finiteRange(p.ring_center_z_min_m, p.ring_center_z_max_m);
  const bool scalars = std::isfinite(p.resolution_m) && p.resolution_m > 0.0 &&
                       std::isfinite(p.cylinder_density_per_m2) &&
                       p.cylinder_density_per_m2 >= 0.0 && std::isfinite(p.min_center_distance_m) &&
                       p.min_center_distance_m >= 0.0 && std::isfinite(p.ring_yaw_max_rad) &&
                       std::isfinite(p.ring_tilt_max_rad) && std::isfinite(p.ring_tube_radius_m) &&
                       p.ring_tube_radius_m >= 0.0;
  const bool counts = p.cylinder_count >= 0 && p.ring_count >= 0 && p.max_attempts_per_obstacle > 0;
  const bool keep_out =
      std::all_of(p.keep_out.begin(), p.keep_out.end(), [](const Aabb& b) { return b.valid(); });
  return ranges && scalars && counts && keep_out && p.region.valid() &&
         p.region.extent().minCoeff() > 0.0;
}

class Sampler {
 public:
  explicit Sampler(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(rng_()); }

 private:
  std::mt19937_64 rng_;
};

Eigen::Matrix3d ringRotation(const Ring& ring) {
  return (Eigen::AngleAxisd(ring.yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ring.tilt, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// Centre-line samples of a hoop, spaced at most a quarter cell apart.
std::vector<Eigen::Vector3d> ringSamples(const Ring& ring, double resolution) {
  const double longest = std::max(ring.half_width, ring.half_height);
  const int count =
      std::max(16, static_cast<int>(std::ceil(kTwoPi * longest / (0.25 * resolution))));
  const Eigen::Matrix3d rotation = ringRotation(ring);
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double angle = kTwoPi * i / count;
    const Eigen::Vector3d local(0.0, ring.half_width * std::cos(angle),
                                ring.half_height * std::sin(angle));
    samples.push_back(ring.center + rotation * local);
  }
  return samples;
}

Aabb ringBounds(const Ring& ring, double resolution) {
  Aabb box{ring.center, ring.center};
  for (const Eigen::Vector3d& s : ringSamples(ring, resolution)) {
    box.min = box.min.cwiseMin(s);
    box.max = box.max.cwiseMax(s);
  }
  return box.inflated(ring.tube_radius);
}

Aabb cylinderBounds(const Cylinder& c) {
  return Aabb{Eigen::Vector3d(c.center.x() - c.radius, c.center.y() - c.radius, c.z_min),
              Eigen::Vector3d(c.center.x() + c.radius, c.center.y() + c.radius, c.z_max)};
}

bool touchesKeepOut(const Aabb& bounds, const ForestParams& p) {
  const Aabb grown = bounds.inflated(p.resolution_m);
  return std::any_of(p.keep_out.begin(), p.keep_out.end(),
                     [&](const Aabb& k) { return grown.intersects(k); });
}

bool spaced(const Eigen::Vector2d& xy, const std::vector<Eigen::Vector2d>& centres,
            double min_distance) {
  return std::all_of(centres.begin(), centres.end(), [&](const Eigen::Vector2d& c) {
    return (c - xy).squaredNorm() >= min_distance * min_distance;
  });
}

int cylinderTarget(const ForestParams& p) {
  if (p.cylinder_density_per_m2 <= 0.0) return p.cylinder_count;
  const Eigen::Vector3d e = p.region.extent();
  return static_cast<int>(std::lround(p.cylinder_density_per_m2 * e.x() * e.y()));
}

void placeCylinders(const ForestParams& p, int target, Sampler& sampler,
                    std::vector<Eigen::Vector2d>& centres, ObstacleSet& out) {
  const double floor = p.region.min.z();
  const double ceiling = p.region.max.z();
  const long attempts = static_cast<long>(target) * p.max_attempts_per_obstacle;
  for (long a = 0; a < attempts && static_cast<int>(out.cylinders.size()) < target; ++a) {
    Cylinder c;
    c.center = Eigen::Vector2d(sampler.uniform(p.region.min.x(), p.region.max.x()),
                               sampler.uniform(p.region.min.y(), p.region.max.y()));
    c.radius = sampler.uniform(p.radius_min_m, p.radius_max_m);
    const double height = sampler.uniform(p.height_min_m, p.height_max_m);
    c.z_min = floor;
    c.z_max = p.floor_to_ceiling ? ceiling : std::min(ceiling, floor + height);
    if (!spaced(c.center, centres, p.min_center_distance_m)) continue;
    if (touchesKeepOut(cylinderBounds(c), p)) continue;
    centres.push_back(c.center);
    out.cylinders.push_back(c);
  }
}

void placeRings(const ForestParams& p, Sampler& sampler, std::vector<Eigen::Vector2d>& centres,
                ObstacleSet& out) {
  const long attempts = static_cast<long>(p.ring_count) * p.max_attempts_per_obstacle;
  for (long a = 0; a < attempts && static_cast<int>(out.rings.size()) < p.ring_count; ++a) {
    Ring r;
    r.center = Eigen::Vector3d(sampler.uniform(p.region.min.x(), p.region.max.x()),
                               sampler.uniform(p.region.min.y(), p.region.max.y()),
                               sampler.uniform(p.ring_center_z_min_m, p.ring_center_z_max_m));
    r.half_width = sampler.uniform(p.ring_radius_min_m, p.ring_radius_max_m);
    r.half_height = sampler.uniform(p.ring_radius_min_m, p.ring_radius_max_m);
    r.yaw = sampler.uniform(-p.ring_yaw_max_rad, p.ring_yaw_max_rad);
    r.tilt = sampler.uniform(-p.ring_tilt_max_rad, p.ring_tilt_max_rad);
    r.tube_radius = p.ring_tube_radius_m;
    const Eigen::Vector2d xy = r.center.head<2>();
    if (!spaced(xy, centres, p.min_center_distance_m)) continue;
    if (touchesKeepOut(ringBounds(r, p.resolution_m), p)) continue;
    centres.push_back(xy);
    out.rings.push_back(r);
  }
}

// Marks every leaf with its centre inside [lo, hi] and `clip` for which inside(centre) holds.
template <typename Inside>
void markLeaves(octomap::OcTree& tree, const Aabb& clip, Eigen::Vector3d lo, Eigen::Vector3d hi,
                const Inside& inside) {
  lo = lo.cwiseMax(clip.min);
  hi = hi.cwiseMin(clip.max);
  if ((lo.array() > hi.array()).any()) return;
  octomap::OcTreeKey k_lo, k_hi;
  for (int axis = 0; axis < 3; ++axis) {
    if (!tree.coordToKeyChecked(lo[axis], k_lo[axis]) ||
        !tree.coordToKeyChecked(hi[axis], k_hi[axis])) {
      return;
    }
  }
  const float occupied = tree.getClampingThresMaxLog();
  octomap::OcTreeKey key;
  for (unsigned kx = k_lo[0]; kx <= k_hi[0]; ++kx) {
    for (unsigned ky = k_lo[1]; ky <= k_hi[1]; ++ky) {
      for (unsigned kz = k_lo[2]; kz <= k_hi[2]; ++kz) {
        key = octomap::OcTreeKey(static_cast<octomap::key_type>(kx),
                                 static_cast<octomap::key_type>(ky),
                                 static_cast<octomap::key_type>(kz));
        const Eigen::Vector3d c(tree.keyToCoord(key[0]), tree.keyToCoord(key[1]),
                                tree.keyToCoord(key[2]));
        if (clip.contains(c) && inside(c)) tree.setNodeValue(key, occupied, true);
      }
    }
  }
}

void markCylinder(octomap::OcTree& tree, const Aabb& clip, const Cylinder& c) {
  const double r2 = c.radius * c.radius;
  const Aabb b = cylinderBounds(c);
  markLeaves(tree, clip, b.min, b.max, [&](const Eigen::Vector3d& p) {
    return (p.head<2>() - c.center).squaredNorm() <= r2 && p.z() >= c.z_min && p.z() <= c.z_max;
  });
}

// True when the segment a-b meets the closed box [lo, hi] (slab test).
bool segmentMeetsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = b[axis] - a[axis];
    if (std::abs(d) < 1e-15) {
      if (a[axis] < lo[axis] || a[axis] > hi[axis]) return false;
      continue;
    }
    double ta = (lo[axis] - a[axis]) / d, tb = (hi[axis] - a[axis]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

void markRing(octomap::OcTree& tree, const Aabb& clip, const Ring& ring, double resolution) {
  const double tube2 = ring.tube_radius * ring.tube_radius;
  const double half = 0.5 * resolution;
  const std::vector<Eigen::Vector3d> samples = ringSamples(ring, resolution);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d& a = samples[i];
    const Eigen::Vector3d& b = samples[(i + 1) % samples.size()];
    // Every leaf the centre line (as a polyline) passes through, so thin hoops have no holes.
    markLeaves(tree, clip, a.cwiseMin(b), a.cwiseMax(b), [&](const Eigen::Vector3d& p) {
      return segmentMeetsBox(a, b, p.array() - half, p.array() + half);
    });
    const Eigen::Vector3d reach = Eigen::Vector3d::Constant(ring.tube_radius);
    markLeaves(tree, clip, a - reach, a + reach,
               [&](const Eigen::Vector3d& p) { return (p - a).squaredNorm() <= tube2; });
  }
}

bool cylinderUsable(const Cylinder& c) {
  return c.center.allFinite() && std::isfinite(c.radius) && c.radius > 0.0 &&
         std::isfinite(c.z_min) && std::isfinite(c.z_max) && c.z_min <= c.z_max;
}

bool ringUsable(const Ring& r) {
  return r.center.allFinite() && std::isfinite(r.half_width) && std::isfinite(r.half_height) &&
         std::isfinite(r.tube_radius) && std::isfinite(r.yaw) && std::isfinite(r.tilt) &&
         r.half_width > 0.0 && r.half_height > 0.0 && r.tube_radius >= 0.0;
}

}  // namespace

const char* toString(ForestStatus status) {
  switch (status) {
    case ForestStatus::kOk:
      return "ok";
    case ForestStatus::kIncomplete:
      return "incomplete";
    case ForestStatus::kInvalidParams:
      return "invalid_params";
  }
  return "unknown";
}

double uniform01(std::uint64_t draw) { return static_cast<double>(draw >> 11) * 0x1.0p-53; }

std::shared_ptr<octomap::OcTree> rasterize(const ObstacleSet& obstacles, double resolution_m,
                                           const Aabb& clip) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0 || !clip.valid()) return nullptr;
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  for (const Cylinder& c : obstacles.cylinders) {
    if (cylinderUsable(c)) markCylinder(*tree, clip, c);
  }
  for (const Ring& r : obstacles.rings) {
    if (ringUsable(r)) markRing(*tree, clip, r, resolution_m);
  }
  for (const Aabb& b : obstacles.boxes) {
    if (!b.valid()) continue;
    markLeaves(*tree, clip, b.min, b.max, [&](const Eigen::Vector3d& p) { return b.contains(p); });
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

Forest generateForest(const ForestParams& params) {
  Forest forest;
  if (!paramsValid(params)) return forest;
  forest.requested_cylinders = cylinderTarget(params);
  forest.requested_rings = params.ring_count;
  if (forest.requested_cylinders < 0) return forest;

  Sampler sampler(params.seed);
  std::vector<Eigen::Vector2d> centres;
  placeCylinders(params, forest.requested_cylinders, sampler, centres, forest.obstacles);
  placeRings(params, sampler, centres, forest.obstacles);

  forest.tree = rasterize(forest.obstacles, params.resolution_m, params.region);
  const bool complete =
      static_cast<int>(forest.obstacles.cylinders.size()) == forest.requested_cylinders &&
      static_cast<int>(forest.obstacles.rings.size()) == forest.requested_rings;
  forest.status = complete ? ForestStatus::kOk : ForestStatus::kIncomplete;
  return forest;
}

}  // namespace flip::world
