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

// Inlier count and MSAC cost sum_j min(r_j^2, tau^2) of one hypothesis.
struct Score {
  int inliers = -1;
  double cost = std::numeric_limits<double>::infinity();
};

bool better(const Score& a, const Score& b) {
  return a.inliers > b.inliers || (a.inliers == b.inliers && a.cost < b.cost);
}

// Scores t on all correspondences; gives up (returns false) as soon as more than max_outliers
// points are outliers, because the hypothesis can then no longer win.
bool scoreHypothesis(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, const Sim3& t,
                     double tau2, int max_outliers, Score& out) {
  const Eigen::Matrix3d a = t.scale * t.rotation;
  const int n = static_cast<int>(src.cols());
  int outliers = 0;
  double cost = 0.0;
  for (int j = 0; j < n; ++j) {
    const double r2 = (dst.col(j) - a * src.col(j) - t.translation).squaredNorm();
    if (r2 < tau2) {
      cost += r2;
    } else {
      cost += tau2;
      if (++outliers > max_outliers) return false;
    }
  }
  out.inliers = n - outliers;
  out.cost = cost;
  return true;
}

// Writes the inlier indices of t (capacity reserved by the caller); returns their sum of r^2.
double classify(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, const Sim3& t,
                double tau2, std::vector<int>& inliers) {
  const Eigen::Matrix3d a = t.scale * t.rotation;
  inliers.clear();
  double sum = 0.0;
  for (int j = 0; j < static_cast<int>(src.cols()); ++j) {
    const double r2 = (dst.col(j) - a * src.col(j) - t.translation).squaredNorm();
    if (r2 < tau2) {
      inliers.push_back(j);
      sum += r2;
    }
  }
  return sum;
}

bool sampleIsDegenerate(const Eigen::Matrix3Xd& c, const int (&idx)[3], double d2, double area) {
  const Eigen::Vector3d ab = c.col(idx[1]) - c.col(idx[0]);
  const Eigen::Vector3d ac = c.col(idx[2]) - c.col(idx[0]);
  const Eigen::Vector3d bc = c.col(idx[2]) - c.col(idx[1]);
  if (ab.squaredNorm() <= d2 || ac.squaredNorm() <= d2 || bc.squaredNorm() <= d2) return true;
  return 0.5 * ab.cross(ac).norm() <= area;
}

// Three distinct indices in [0, n), n >= 3, from one RNG (modulo bias ~ n / 2^64, negligible).
void drawSample(std::mt19937_64& rng, int n, int (&idx)[3]) {
  const auto un = static_cast<std::uint64_t>(n);
  int i = static_cast<int>(rng() % un);
  int j = static_cast<int>(rng() % (un - 1));
  int k = static_cast<int>(rng() % (un - 2));
  if (j >= i) ++j;
  const int lo = std::min(i, j);
  const int hi = std::max(i, j);
  if (k >= lo) ++k;
  if (k >= hi) ++k;
  idx[0] = i;
  idx[1] = j;
  idx[2] = k;
}

// k = log(1 - p) / log(1 - w^3), with 1 - w^3 clamped away from 0 and 1.
double requiredIterations(int inliers, int n, double confidence) {
  constexpr double kEps = 1e-12;
  const double w = static_cast<double>(inliers) / n;
  const double miss = std::clamp(1.0 - w * w * w, kEps, 1.0 - kEps);
  return std::log(1.0 - confidence) / std::log(miss);
}

bool usableHypothesis(const Sim3& t, const Sim3RansacParams& p) {
  return t.scale >= p.min_scale && t.scale <= p.max_scale && t.rotation.allFinite() &&
         t.translation.allFinite();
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

bool isValid(const Sim3RansacParams& p) {
  return p.inlier_threshold_m > 0.0 && p.confidence > 0.0 && p.confidence < 1.0 &&
         p.max_iterations >= 1 && p.min_inliers >= 3 && p.min_scale > 0.0 &&
         p.max_scale > p.min_scale && p.min_sample_distance_m >= 0.0 &&
         p.min_sample_area_m2 >= 0.0 && p.refine_iterations >= 0 && std::isfinite(p.max_scale);
}

Sim3Estimate ransacSim3(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                        const Sim3RansacParams& params, const Sim3* warm_start) {
  Sim3Ransac ransac(params);
  return ransac.estimate(src, dst, warm_start);
}

const Sim3Estimate& Sim3Ransac::estimate(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                                         const Sim3* warm_start) {
  Sim3Estimate& r = result_;
  r.transform = Sim3{};
  r.inliers.clear();
  r.iterations = 0;
  r.degenerate_samples = 0;
  r.rms_inlier_residual_m = 0.0;
  r.status = checkInput(src, dst);
  if (r.status != Sim3Status::kOk) return r;
  if (!isValid(params_)) {
    r.status = Sim3Status::kInvalidParameters;
    return r;
  }
  const int n = static_cast<int>(src.cols());
  const double tau2 = params_.inlier_threshold_m * params_.inlier_threshold_m;
  const double d2 = params_.min_sample_distance_m * params_.min_sample_distance_m;
  r.inliers.reserve(n);
  scratch_.reserve(n);

  // Steps 2-5 of algorithms.md 5.2: hypotheses, scoring, adaptive iteration count.
  Score best;
  Sim3 best_model;
  bool any_sample = false;  // a non-degenerate sample (or a warm start) was drawn
  double needed = params_.max_iterations;
  const auto consider = [&](const Sim3& h) {
    any_sample = true;
    if (!usableHypothesis(h, params_)) return;
    const int max_outliers = best.inliers >= 0 ? n - best.inliers : n;
    Score s;
    if (!scoreHypothesis(src, dst, h, tau2, max_outliers, s) || !better(s, best)) return;
    if (s.inliers > best.inliers) needed = requiredIterations(s.inliers, n, params_.confidence);
    best = s;
    best_model = h;
  };
  if (warm_start != nullptr) {
    ++r.iterations;
    consider(*warm_start);
  }
  std::mt19937_64 rng(params_.seed);
  int idx[3];
  while (r.iterations < params_.max_iterations && r.iterations < needed) {
    ++r.iterations;
    drawSample(rng, n, idx);
    if (sampleIsDegenerate(src, idx, d2, params_.min_sample_area_m2) ||
        sampleIsDegenerate(dst, idx, d2, params_.min_sample_area_m2)) {
      ++r.degenerate_samples;
      continue;
    }
    const Moments m = computeMoments(src, dst, 3, [&idx](int k) { return idx[k]; });
    Sim3 h;
    solveMoments(m, true, false, h);
    consider(h);
  }
  if (best.inliers < params_.min_inliers) {
    r.status = any_sample ? Sim3Status::kNoConsensus : Sim3Status::kDegenerate;
    if (best.inliers >= 0) r.transform = best_model;
    return r;
  }

  // Step 6: least-squares refit on the inliers, then re-classify and refit until stable.
  Sim3 model = best_model;
  double sum_r2 = classify(src, dst, model, tau2, scratch_);
  for (int pass = 0; pass <= params_.refine_iterations; ++pass) {
    const int count = static_cast<int>(scratch_.size());
    const Moments m = computeMoments(src, dst, count, [this](int k) { return scratch_[k]; });
    Sim3 fit;
    solveMoments(m, true, false, fit);
    if (!usableHypothesis(fit, params_)) break;
    const double fit_r2 = classify(src, dst, fit, tau2, r.inliers);
    if (static_cast<int>(r.inliers.size()) < params_.min_inliers) break;
    model = fit;
    sum_r2 = fit_r2;
    const bool stable = r.inliers == scratch_;
    std::swap(scratch_, r.inliers);
    if (stable) break;
  }
  r.inliers = scratch_;
  r.transform = model;
  r.rms_inlier_residual_m = std::sqrt(sum_r2 / static_cast<double>(scratch_.size()));
  r.status = Sim3Status::kOk;
  return r;
}

}  // namespace flip::planning
