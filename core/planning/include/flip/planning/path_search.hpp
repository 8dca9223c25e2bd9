// Front end of the planner: a bounded A* on a uniform grid over the distance field, used for the
// initial guess only when the straight line to the local target is blocked (as Quan et al. do).
#pragma once

#include "flip/planning/distance_field.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace flip::planning {

struct PathSearchParams {
  double resolution_m = 0.3;  // grid cell size; coarser is faster, finer passes narrower gaps
  double clearance_m = 0.4;   // a cell is free when the signed distance at its centre >= this
  double margin_m = 4.0;      // search box = bounding box of start and goal grown by this
  double z_min = 0.3;         // search box vertical bounds (world frame, m)
  double z_max = 6.0;
  int max_expansions = 40000;  // cap on expanded cells; the search gives up beyond it
  double check_step_m = 0.1;   // sampling step for straight-line clearance checks
};

enum class PathStatus {
  kOk,
  kStraightLine,       // the straight segment is clear: the path is just [start, goal]
  kGoalBlocked,        // no free cell near the goal
  kNoPath,             // the open list emptied: start and goal are not connected in the box
  kTooManyExpansions,  // max_expansions reached
  kInvalidInput,       // non-finite points or parameters
};
const char* toString(PathStatus status);

struct PathResult {
  PathStatus status = PathStatus::kInvalidInput;
  std::vector<Eigen::Vector3d>
      points;  // start ... goal (goal may be moved to the nearest free cell)
  int expansions = 0;
};

class PathSearch {
 public:
  explicit PathSearch(PathSearchParams params = {}) : params_(params) {}
  const PathSearchParams& params() const { return params_; }
  void setParams(const PathSearchParams& params) { params_ = params; }

  // True when every sample of the segment a-b has distance >= clearance.
  bool segmentClear(const DistanceField& field, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b) const;

  PathResult search(const DistanceField& field, const Eigen::Vector3d& start,
                    const Eigen::Vector3d& goal);

 private:
  int index(int x, int y, int z) const { return (z * ny_ + y) * nx_ + x; }
  Eigen::Vector3d centre(int idx) const;
  bool cellFree(const DistanceField& field, int idx);
  void shortcut(const DistanceField& field, std::vector<Eigen::Vector3d>& path) const;

  PathSearchParams params_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int nx_ = 0, ny_ = 0, nz_ = 0;
  // Workspaces reused across searches.
  std::vector<float> g_;
  std::vector<int> parent_;
  std::vector<std::uint8_t> state_;  // 0 unknown, 1 free, 2 blocked; bit 4 = closed
};

}  // namespace flip::planning
