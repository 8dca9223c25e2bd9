// The obstacle distance interface the planner optimizes against. The map backend (core/world:
// an ESDF built from an OctoMap) implements it; tests use analytic fields.
#pragma once

#include <Eigen/Core>

namespace flip::planning {

class DistanceField {
 public:
  virtual ~DistanceField() = default;
  // Signed distance (m) from p to the nearest obstacle surface: positive in free space, negative
  // inside obstacles. Writes the gradient (unit-ish, pointing away from the obstacle) when grad is
  // not null. Points outside the mapped volume return the distance of the nearest mapped point.
  virtual double distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const = 0;
};

// A field with no obstacles (distance +infinity is avoided: a large constant, zero gradient).
class FreeSpaceField final : public DistanceField {
 public:
  double distance(const Eigen::Vector3d& /*p*/, Eigen::Vector3d* grad) const override {
    if (grad != nullptr) grad->setZero();
    return 1e3;
  }
};

}  // namespace flip::planning
