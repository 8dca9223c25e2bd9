// Internals shared by the Sim(3) sources (sim3.cpp: closed forms; sim3_ransac.cpp: RANSAC):
// the moments of a correspondence set and the closed-form solve from them. Not a public header.
#pragma once

#include "flip/planning/sim3.hpp"

#include <Eigen/Core>

namespace flip::planning::detail {

// Spread below this (mean squared distance to the centroid, m^2) counts as coincident points.
inline constexpr double kMinVariance = 1e-12;
// Second / first principal variance below this ratio counts as collinear.
inline constexpr double kCollinearRatio = 1e-10;

// Centroids and centred second moments of a correspondence set (sums, not means).
struct Moments {
  int n = 0;
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sxy = Eigen::Matrix3d::Zero();  // sum (y - my)(x - mx)^T
  double sum_xx = 0.0;                            // sum |x - mx|^2
  // Only for the degeneracy test (filled by computeMoments, not by the RANSAC refit).
  Eigen::Matrix3d sxx = Eigen::Matrix3d::Zero();  // sum (x - mx)(x - mx)^T
  Eigen::Matrix3d syy = Eigen::Matrix3d::Zero();  // sum (y - my)(y - my)^T
};

// Two passes (centroid, then centred sums) over the columns index(0..n-1).
template <typename Index>
Moments computeMoments(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, int n,
                       Index index) {
  Moments m;
  m.n = n;
  for (int k = 0; k < n; ++k) {
    m.mean_x += src.col(index(k));
    m.mean_y += dst.col(index(k));
  }
  m.mean_x /= n;
  m.mean_y /= n;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d x = src.col(index(k)) - m.mean_x;
    const Eigen::Vector3d y = dst.col(index(k)) - m.mean_y;
    m.sxy.noalias() += y * x.transpose();
    m.sxx.noalias() += x * x.transpose();
    m.syy.noalias() += y * y.transpose();
  }
  m.sum_xx = m.sxx.trace();
  return m;
}

// Closed-form solution from the moments. With check_degenerate, reports kDegenerate but still
// writes a least-squares minimiser (not unique then).
Sim3Status solveMoments(const Moments& m, bool with_scale, bool check_degenerate, Sim3& out);

// Sizes only (kSizeMismatch, kTooFewPoints), then also finiteness (kNonFinite).
Sim3Status checkSizes(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst);
Sim3Status checkInput(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst);

}  // namespace flip::planning::detail
