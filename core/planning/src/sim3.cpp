// Sim(3) with known correspondences, closed forms: Umeyama (1991) with scale and the det(U)det(V)
// reflection guard, the 3-point solver for RANSAC samples, and the IRLS fit of FLIP Eq. 6.
#include "flip/planning/sim3.hpp"

#include "sim3_detail.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace flip::planning {

const char* toString(Sim3Status status) {
  switch (status) {
    case Sim3Status::kOk:
      return "ok";
    case Sim3Status::kTooFewPoints:
      return "fewer than 3 correspondences";
    case Sim3Status::kSizeMismatch:
      return "src and dst sizes differ";
    case Sim3Status::kNonFinite:
      return "non-finite input";
    case Sim3Status::kDegenerate:
      return "degenerate (coincident or collinear) points";
    case Sim3Status::kNoConsensus:
      return "no consensus";
    case Sim3Status::kInvalidParameters:
      return "invalid parameters";
  }
  return "unknown";
}

namespace {

using detail::kCollinearRatio;
using detail::kMinVariance;

bool isDegenerateCloud(const Eigen::Matrix3d& scatter, int n) {
  if (scatter.trace() / n <= kMinVariance) return true;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  return ev[1] <= kCollinearRatio * ev[2];
}

}  // namespace

namespace detail {

Sim3Status solveMoments(const Moments& m, bool with_scale, bool check_degenerate, Sim3& out) {
  const double sum_xx = m.sum_xx;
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
  const Eigen::Vector3d& sv = svd.singularValues();
  out.scale = with_scale ? (sv[0] + sv[1] + d * sv[2]) / sum_xx : 1.0;
  out.translation = m.mean_y - out.scale * (out.rotation * m.mean_x);
  if (check_degenerate && (isDegenerateCloud(m.sxx, m.n) || isDegenerateCloud(m.syy, m.n))) {
    return Sim3Status::kDegenerate;
  }
  return Sim3Status::kOk;
}

Sim3Status checkSizes(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst) {
  if (src.cols() != dst.cols()) return Sim3Status::kSizeMismatch;
  if (src.cols() < 3) return Sim3Status::kTooFewPoints;
  return Sim3Status::kOk;
}

Sim3Status checkInput(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst) {
  const Sim3Status sizes = checkSizes(src, dst);
  if (sizes != Sim3Status::kOk) return sizes;
  if (!src.allFinite() || !dst.allFinite()) return Sim3Status::kNonFinite;
  return Sim3Status::kOk;
}

}  // namespace detail

using detail::checkInput;
using detail::computeMoments;
using detail::Moments;
using detail::solveMoments;

UmeyamaResult umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool with_scale) {
  UmeyamaResult r;
  r.status = checkInput(src, dst);
  if (r.status != Sim3Status::kOk) return r;
  const int n = static_cast<int>(src.cols());
  const Moments m = computeMoments(src, dst, n, [](int k) { return k; });
  r.status = solveMoments(m, with_scale, true, r.transform);
  return r;
}

UmeyamaResult robustSim3(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, int iterations) {
  UmeyamaResult r = umeyama(src, dst);
  if (r.status != Sim3Status::kOk) return r;
  constexpr double kResidualFloor = 1e-6;  // m: caps the weight of an exactly fitting point
  const int n = static_cast<int>(src.cols());
  const auto objective = [&](const Sim3& t, Eigen::VectorXd* weights) {
    const Eigen::Matrix3d a = t.scale * t.rotation;
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const double res = (dst.col(j) - a * src.col(j) - t.translation).norm();
      sum += res;
      if (weights != nullptr) (*weights)[j] = 1.0 / std::max(res, kResidualFloor);
    }
    return sum;
  };
  Eigen::VectorXd w(n);
  double previous = objective(r.transform, &w);
  for (int it = 0; it < iterations; ++it) {
    // Majorise-minimise: ||r|| <= r^2 / (2 ||r_old||) + ||r_old|| / 2, so the weighted
    // least-squares step (weights 1 / ||r_old||, normalised to mean 1) never increases Eq. 6.
    w *= n / w.sum();
    Moments m;
    m.n = n;
    for (int j = 0; j < n; ++j) {
      m.mean_x += w[j] * src.col(j);
      m.mean_y += w[j] * dst.col(j);
    }
    m.mean_x /= n;
    m.mean_y /= n;
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d x = src.col(j) - m.mean_x;
      m.sxy.noalias() += w[j] * (dst.col(j) - m.mean_y) * x.transpose();
      m.sum_xx += w[j] * x.squaredNorm();
    }
    Sim3 fit;
    if (solveMoments(m, true, false, fit) != Sim3Status::kOk) break;
    Eigen::VectorXd w_next(n);
    const double value = objective(fit, &w_next);
    if (!(value <= previous)) break;
    r.transform = fit;
    w = w_next;
    const bool converged = previous - value <= 1e-9 * previous;
    previous = value;
    if (converged) break;
  }
  return r;
}

UmeyamaResult umeyamaThreePoints(const Eigen::Matrix3d& src, const Eigen::Matrix3d& dst) {
  UmeyamaResult r;
  if (!src.allFinite() || !dst.allFinite()) {
    r.status = Sim3Status::kNonFinite;
    return r;
  }
  // Orthonormal frames (e1, e2 in the triangle's plane, n its normal), right-handed.
  const auto frame = [](const Eigen::Matrix3d& p, Eigen::Matrix3d& f) {
    const Eigen::Vector3d ab = p.col(1) - p.col(0);
    const Eigen::Vector3d normal = ab.cross(p.col(2) - p.col(0));
    const double scale2 = ab.squaredNorm() + (p.col(2) - p.col(0)).squaredNorm();
    if (!(normal.squaredNorm() > kCollinearRatio * scale2 * scale2)) return false;
    f.col(0) = ab.normalized();
    f.col(2) = normal.normalized();
    f.col(1) = f.col(2).cross(f.col(0));
    return true;
  };
  Eigen::Matrix3d a;
  Eigen::Matrix3d b;
  if (!frame(src, a) || !frame(dst, b)) {
    r.status = Sim3Status::kDegenerate;
    return r;
  }
  const Eigen::Vector3d mx = src.rowwise().mean();
  const Eigen::Vector3d my = dst.rowwise().mean();
  const Eigen::Matrix3d xc = src.colwise() - mx;
  const Eigen::Matrix3d yc = dst.colwise() - my;
  // In-plane cross-covariance C = B2^T Sxy A2; both clouds are planar, so Sxy = B2 C A2^T.
  const Eigen::Matrix<double, 2, 3> xa = a.leftCols<2>().transpose() * xc;
  const Eigen::Matrix<double, 2, 3> yb = b.leftCols<2>().transpose() * yc;
  const Eigen::Matrix2d c = yb * xa.transpose();
  // Best in-plane rotation. Each frame's normal follows its own triangle, so both triangles are
  // counter-clockwise in their frames and det C > 0 (Cauchy-Binet over the three centred points):
  // the det(U) det(V) correction of Umeyama is then always the rotation branch below.
  const double p = c(0, 0) + c(1, 1);
  const double q = c(1, 0) - c(0, 1);
  const double trace = std::hypot(p, q);  // sigma1 + sigma2
  const double sum_xx = xc.squaredNorm();
  if (!(trace > 0.0) || !(sum_xx > 0.0)) {
    r.status = Sim3Status::kDegenerate;
    return r;
  }
  Eigen::Matrix2d m;
  m << p / trace, -q / trace, q / trace, p / trace;
  Sim3& t = r.transform;
  t.rotation = b.leftCols<2>() * m * a.leftCols<2>().transpose() + b.col(2) * a.col(2).transpose();
  t.scale = trace / sum_xx;
  t.translation = my - t.scale * (t.rotation * mx);
  r.status = Sim3Status::kOk;
  return r;
}

}  // namespace flip::planning
