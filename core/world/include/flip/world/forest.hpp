// Seeded obstacle maps: a random forest of vertical cylinders plus optional tilted elliptic hoops
// (like the random_forest map of ZJU-FAST-Lab's planners), rasterized into an octomap::OcTree.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "flip/world/aabb.hpp"

namespace flip::world {

// A vertical cylinder: axis at (center.x, center.y), solid from z_min to z_max (m).
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z_min = 0.0;
  double z_max = 0.0;
};

// An elliptic hoop (a torus-like tube around an ellipse). Before rotation the ellipse lies in the
// y-z plane (its normal is +x, the usual flight direction) with semi-axes `half_width` along y and
// `half_height` along z; it is then tilted by `tilt` about the y axis and turned by `yaw` about z.
struct Ring {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double half_width = 0.0;   // m
  double half_height = 0.0;  // m
  double tube_radius = 0.0;  // m, the hoop's thickness / 2
  double yaw = 0.0;          // rad
  double tilt = 0.0;         // rad
};

// Explicit obstacles; what the world rasterizes and the replay draws.
struct ObstacleSet {
  std::vector<Cylinder> cylinders;
  std::vector<Ring> rings;
  std::vector<Aabb> boxes;  // solid boxes (walls, test fixtures)
};

struct ForestParams {
  // Obstacle region (m). Cylinder axes and ring centres are drawn inside its x-y extent; min.z is
  // the floor and max.z the ceiling; occupied cells are clipped to it. Default: the anchors' 34x15
  // m.
  Aabb region{Eigen::Vector3d(-17.0, -7.5, 0.0), Eigen::Vector3d(17.0, 7.5, 3.0)};
  // Number of cylinders; ignored when cylinder_density_per_m2 > 0.
  int cylinder_count = 60;
  // Cylinders per square metre of the region's x-y area (0: use cylinder_count). 0.12 is the
  // anchors' density; raise it for a harder forest.
  double cylinder_density_per_m2 = 0.0;
  double radius_min_m = 0.125;  // cylinder radius range (anchor: diameter 0.25-0.75 m)
  double radius_max_m = 0.375;
  double height_min_m = 2.0;  // cylinder height range above region.min.z (anchor: 2-3 m)
  double height_max_m = 3.0;
  bool floor_to_ceiling = false;  // true: every cylinder spans region.min.z..region.max.z
  // Minimum horizontal distance between obstacle centres (cylinders and rings), m. Keep it above
  // twice the largest radius plus the drone's size if the forest must stay passable.
  double min_center_distance_m = 0.8;

  int ring_count = 0;              // hoops (anchor: 20); 0 disables them
  double ring_radius_min_m = 1.0;  // semi-axis range, drawn independently for width and height
  double ring_radius_max_m = 1.2;
  double ring_center_z_min_m = 0.7;  // hoop centre height range (m)
  double ring_center_z_max_m = 3.0;
  double ring_yaw_max_rad = 0.5;    // yaw drawn in [-max, max] about +x facing
  double ring_tilt_max_rad = 0.0;   // tilt drawn in [-max, max]; 0 keeps hoops upright
  double ring_tube_radius_m = 0.1;  // hoop thickness / 2; at least half a cell is always marked

  // Boxes that stay free (start and goal areas): no obstacle whose bounding box, inflated by one
  // cell, touches a keep-out box is placed, so no occupied leaf overlaps one.
  std::vector<Aabb> keep_out;

  double resolution_m = 0.1;  // octree leaf size (m); the anchors use 0.1
  std::uint64_t seed = 0;     // same params and seed -> the same map, on every platform
  // Placement tries per requested obstacle before giving up (dense forests fill up).
  int max_attempts_per_obstacle = 100;
};

enum class ForestStatus {
  kOk,             // every requested obstacle was placed
  kIncomplete,     // fewer obstacles fit than requested (spacing or keep-out); the map is valid
  kInvalidParams,  // a range is empty or non-finite, a count is negative, or resolution <= 0
};
const char* toString(ForestStatus status);

struct Forest {
  ForestStatus status = ForestStatus::kInvalidParams;
  ObstacleSet obstacles;
  int requested_cylinders = 0;
  int requested_rings = 0;
  std::shared_ptr<octomap::OcTree> tree;  // occupied leaves only, pruned; null on kInvalidParams
};

// Draws the obstacles (std::mt19937_64 with a portable uniform mapping) and rasterizes them.
Forest generateForest(const ForestParams& params);

// Rasterizes explicit obstacles: every leaf whose centre lies inside an obstacle and inside `clip`
// is set to the octree's maximum occupancy; the tree is then pruned. A ring always marks the
// leaves its centre line passes through, so thin hoops have no holes. Non-finite or degenerate
// obstacles are skipped. resolution_m must be > 0 (otherwise nullptr).
std::shared_ptr<octomap::OcTree> rasterize(const ObstacleSet& obstacles, double resolution_m,
                                           const Aabb& clip);

// Uniform double in [0, 1) from the top 53 bits of one draw: same sequence on every platform,
// unlike std::uniform_real_distribution.
double uniform01(std::uint64_t draw);

}  // namespace flip::world
