// Sim(3) with known correspondences: Umeyama (1991) closed form with scale and the det(U)det(V)
// reflection guard, and a seeded, allocation-free-per-iteration RANSAC around it (FLIP Eq. 9).
#include "flip/planning/sim3.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace flip::planning {

const char* toString(Sim3Status status) {
  switch (status) {
    case Sim3Status::kOk: return "ok";
    case Sim3Status::kTooFewPoints: return "fewer than 3 correspondences";
    case Sim3Status::kSizeMismatch: return "src and dst sizes differ";
    case Sim3Status::kNonFinite: return "non-finite input";
    case Sim3Status::kDegenerate: return "degenerate (coincident or collinear) points";
    case Sim3Status::kNoConsensus: return "no consensus";
    case Sim3Status::kInvalidParameters: return "invalid parameters";
  }
  return "unknown";
}

namespace {

// Spread below this (mean squared distance to the centroid, m^2) counts as coincident points.
constexpr double kMinVariance = 1e-12;
// Second / first principal variance below this ratio counts as collinear.
constexpr double kCollinearRatio = 1e-10;

// Centroids and centred second moments of a correspondence set (sums, not means).
struct Moments {
  int n = 0;
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_y = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sxy = Eigen::Matrix3d::Zero();  // sum (y - my)(x - mx)^T
  Eigen::Matrix3d sxx = Eigen::Matrix3d::Zero();  // sum (x - mx)(x - mx)^T
  Eigen::Matrix3d syy = Eigen::Matrix3d::Zero();  // sum (y - my)(y - my)^T
};

// Two passes (centroid, then centred sums) over the columns index(0..n-1).
template <typename Index>
Moments computeMoments(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, int n, Index index) {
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
  return m;
}

bool isDegenerateCloud(const Eigen::Matrix3d& scatter, int n) {
  if (scatter.trace() / n <= kMinVariance) return true;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  return ev[1] <= kCollinearRatio * ev[2];
}

// Closed-form solution from the moments. With check_degenerate, reports kDegenerate but still
// writes a least-squares minimiser (not unique then).
Sim3Status solveMoments(const Moments& m, bool with_scale, bool check_degenerate, Sim3& out) {
  const double sum_xx = m.sxx.trace();
  if (sum_xx / m.n <= kMinVariance) {
    // All src points coincide: any rotation and scale fit equally well; keep the simplest.
    out.scale = 1.0;
    out.rotation.setIdentity();
    out.translation = m.mean_y - m.mean_x;
    return Sim3Status::kDegenerate;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.sxy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  const double d = u.determinant() * v.determinant() < 0.0 ? -1.0 : 1.0;
  Eigen::Matrix3d u_s = u;
  u_s.col(2) *= d;
  out.rotation.noalias() = u_s * v.transpose();
  const Eigen::Vector3d sv = svd.singularValues();
  out.scale = with_scale ? (sv[0] + sv[1] + d * sv[2]) / sum_xx : 1.0;
  out.translation = m.mean_y - out.scale * (out.rotation * m.mean_x);
  if (check_degenerate && (isDegenerateCloud(m.sxx, m.n) || isDegenerateCloud(m.syy, m.n))) {
    return Sim3Status::kDegenerate;
  }
  return Sim3Status::kOk;
}

Sim3Status checkInput(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst) {
  if (src.cols() != dst.cols()) return Sim3Status::kSizeMismatch;
  if (src.cols() < 3) return Sim3Status::kTooFewPoints;
  if (!src.allFinite() || !dst.allFinite()) return Sim3Status::kNonFinite;
  return Sim3Status::kOk;
}

}  // namespace

UmeyamaResult umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool with_scale) {
  UmeyamaResult r;
  r.status = checkInput(src, dst);
  if (r.status != Sim3Status::kOk) return r;
  const int n = static_cast<int>(src.cols());
  const Moments m = computeMoments(src, dst, n, [](int k) { return k; });
  r.status = solveMoments(m, with_scale, true, r.transform);
  return r;
}

}  // namespace flip::planning
