// The obstacle distance interface the planner optimizes against. The map backend (core/world:
// an ESDF built from an OctoMap) implements it; tests use analytic fields.
#pragma once

#include <Eigen/Core>

#include <utility>
#include <vector>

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

namespace flip::planning {

// A base field (may be null: free space) with extra spherical obstacles on top, e.g. agents that
// hover in the way, for the front end's path search. Distance = min(base, |p - c| - radius).
class SpheresOverField final : public DistanceField {
 public:
  SpheresOverField(const DistanceField* base, std::vector<Eigen::Vector3d> centres, double radius)
      : base_(base), centres_(std::move(centres)), radius_(radius) {}
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const override {
    double best = base_ != nullptr ? base_->distance(p, grad) : 1e3;
    if (base_ == nullptr && grad != nullptr) grad->setZero();
    for (const Eigen::Vector3d& c : centres_) {
      const Eigen::Vector3d d = p - c;
      const double n = d.norm();
      if (n - radius_ < best) {
        best = n - radius_;
        if (grad != nullptr) *grad = n > 1e-9 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::UnitZ();
      }
    }
    return best;
  }

 private:
  const DistanceField* base_;
  std::vector<Eigen::Vector3d> centres_;
  double radius_;
};

}  // namespace flip::planning
