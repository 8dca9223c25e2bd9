// Signed Euclidean distance field over a box, built once from an OctoMap: exact EDT of free and of
// occupied cells (Felzenszwalb-Huttenlocher 1D passes), trilinear distance and analytic gradient.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "flip/common/result.hpp"
#include "flip/planning/distance_field.hpp"
#include "flip/world/aabb.hpp"

namespace flip::world {

struct EsdfParams {
  // Mapped volume (m). Put its corners on multiples of resolution_m (and of the octree's leaf
  // size) so cells line up with leaves; the grid is extended by one cell beyond an enabled floor
  // or ceiling so the plane has occupied cells to push away from.
  Aabb bounds{Eigen::Vector3d(-20.0, -10.0, 0.0), Eigen::Vector3d(20.0, 10.0, 5.0)};
  // Cell size (m). Memory is 4 bytes per cell: 0.2 m keeps a 50 x 20 x 6 m map near 3 MiB, 0.1 m
  // costs 8x more. Use a multiple of the octree leaf size; coarser cells inflate obstacles by up
  // to one cell (conservative), never shrink them.
  double resolution_m = 0.2;
  bool floor_enabled = true;  // everything below floor_z_m is an obstacle
  double floor_z_m = 0.0;
  bool ceiling_enabled = false;  // everything above ceiling_z_m is an obstacle
  double ceiling_z_m = 5.0;
  // Refuse grids above this many cells (4 bytes each) instead of allocating them; raise it only
  // for a big map on a machine with memory to spare.
  std::size_t max_cells = 16u << 20;
};

enum class EsdfStatus {
  kOk,             // the map is built
  kInvalidParams,  // non-finite or empty bounds, resolution <= 0, or floor above ceiling
  kTooLarge,       // the grid would exceed max_cells
};
const char* toString(EsdfStatus status);

class EsdfMap;

struct EsdfBuild {
  EsdfStatus status = EsdfStatus::kInvalidParams;
  std::unique_ptr<EsdfMap> map;    // null unless kOk
  std::size_t occupied_cells = 0;  // cells counted as obstacle (octree leaves, floor, ceiling)
};

// Cells are cubes of side resolution; cell (i, j, k) has its centre at
// origin + (i + 0.5, j + 0.5, k + 0.5) * resolution. A cell is an obstacle when it overlaps an
// occupied octree leaf (free and unknown leaves are free space: the map is global and known).
// Stored value: for a free cell, the distance from its centre to the nearest obstacle cell centre
// minus half a cell; for an obstacle cell, minus (distance to the nearest free cell centre minus
// half a cell). So the zero level lies on the cell faces between free and occupied, and the
// value is negative inside obstacles, giving the optimizer a gradient out of them.
//
// Why not dynamicEDT3D (libdynamicedt3d): it is unsigned (zero everywhere inside an obstacle, so
// no gradient out of one), keeps about 25 bytes per cell against 4 here (a 24-byte dataCell plus
// an occupancy byte), works only at the octree's leaf size, and its incremental updates buy nothing
// for a map that is built once. The FH passes here are exact, signed and fast.
class EsdfMap final : public planning::DistanceField {
 public:
  static EsdfBuild build(const octomap::OcTree& tree, const EsdfParams& params);

  // Signed distance (m), trilinear in the cell-centre values, and its exact gradient (the
  // interpolant's, so it is discontinuous across cell faces). Outside the grid the query is
  // clamped to the nearest point of the cell-centre box: distance and gradient of that point (the
  // gradient still points away from obstacles there). Non-finite p: NaN and a zero gradient.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const override;

  // The map as bytes (a header, then the cell values) and back: fromBytes() reads the values in
  // place, without copying, from memory that `owner` keeps alive (a file mapping shared by every
  // agent of a host: docs/world.md, "Distance field"). Errors name what is wrong.
  std::vector<uint8_t> toBytes() const;
  static Result<std::unique_ptr<EsdfMap>> fromBytes(const uint8_t* data, std::size_t size,
                                                    std::shared_ptr<const void> owner);

  // Stored value of a cell (m); indices must lie in [0, size()).
  float cellValue(int i, int j, int k) const { return values_[index(i, j, k)]; }
  Eigen::Vector3d cellCenter(int i, int j, int k) const {
    return origin_ + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * resolution_;
  }
  Eigen::Vector3i size() const { return size_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  // Bytes of the distance values (the object itself adds a few dozen), owned or viewed.
  std::size_t memoryBytes() const { return cell_count_ * sizeof(float); }

 private:
  EsdfMap() = default;
  std::size_t index(int i, int j, int k) const {
    using Index = std::size_t;
    return Index(i) + Index(size_.x()) * (Index(j) + Index(size_.y()) * Index(k));
  }

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  double resolution_ = 0.0;
  std::vector<float> owned_;            // the values when built here
  std::shared_ptr<const void> viewed_;  // keeps viewed values alive (fromBytes)
  const float* values_ = nullptr;       // owned_.data() or into viewed memory
  std::size_t cell_count_ = 0;
};

// Squared 1D distance transform (Felzenszwalb & Huttenlocher 2012): out[q] = min_p (q - p)^2 + f[p]
// over the sites p with finite f[p]; +infinity everywhere when there is none. v and z are
// workspaces of n and n + 1 entries. Exposed for its own test.
void squaredDistanceTransform1d(const double* f, int n, double* out, int* v, double* z);

}  // namespace flip::world
