// Axis-aligned box in the world frame (metres): the region, keep-out and bounds type of core/world.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace flip::world {

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();

  // True when min <= max on every axis and every bound is finite.
  bool valid() const {
    return min.allFinite() && max.allFinite() && (min.array() <= max.array()).all();
  }
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  // True when the interiors overlap (touching faces do not count).
  bool intersects(const Aabb& other) const {
    return (min.array() < other.max.array()).all() && (other.min.array() < max.array()).all();
  }
  Aabb inflated(double margin) const { return Aabb{min.array() - margin, max.array() + margin}; }
  Eigen::Vector3d extent() const { return max - min; }
  // Euclidean distance from p to the box (0 inside).
  double distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = (min - p).cwiseMax(p - max).cwiseMax(0.0);
    return d.norm();
  }
};

}  // namespace flip::world
