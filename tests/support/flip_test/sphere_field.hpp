// A sphere obstacle with its exact signed distance and gradient, for cost-term tests.
#pragma once

#include <Eigen/Core>

#include "flip/planning/distance_field.hpp"

namespace flip_test {

class SphereField final : public flip::planning::DistanceField {
 public:
  SphereField(const Eigen::Vector3d& centre, double radius) : centre_(centre), radius_(radius) {}
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const override {
    const Eigen::Vector3d d = p - centre_;
    const double n = d.norm();
    if (grad != nullptr) *grad = d / n;
    return n - radius_;
  }

 private:
  Eigen::Vector3d centre_;
  double radius_;
};

}  // namespace flip_test
