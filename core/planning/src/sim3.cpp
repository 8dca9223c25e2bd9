// Sim(3) with known correspondences: Umeyama (1991) closed form with scale and the det(U)det(V)
// reflection guard, and a seeded, allocation-free-per-iteration RANSAC around it (FLIP Eq. 9).
#include "flip/planning/sim3.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <bit>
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
  const Eigen::Vector3d sv = svd.singularValues();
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

// Transposes m into out[0..n) = x, [n..2n) = y, [2n..3n) = z; false if any entry is not finite.
// Non-finite = all exponent bits set, so adding one exponent unit carries into bit 63; OR-ing
// those sums keeps the test branch-free and vectorisable.
bool copyFinite(const Eigen::Matrix3Xd& m, double* out) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
  constexpr std::uint64_t kExponentUnit = 0x0010000000000000ULL;
  const auto n = static_cast<int>(m.cols());
  const double* in = m.data();
  std::uint64_t carry = 0;
  for (int c = 0; c < 3; ++c) {
    double* row = out + c * n;
    for (int j = 0; j < n; ++j) {
      const double v = in[3 * j + c];
      row[j] = v;
      carry |= (std::bit_cast<std::uint64_t>(v) & kExponent) + kExponentUnit;
    }
  }
  return (carry >> 63) == 0;
}

// The scoring kernel is also compiled for x86-64-v3 (AVX2, FMA) and picked at load time where the
// CPU has it: about 20 % off a 1000-point RANSAC. GCC only (clang spells the targets differently).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FLIP_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define FLIP_VECTOR_CLONES
#endif

// Structure-of-arrays view of the correspondences: coordinate c of point j is s[c][j], d[c][j].
// Plain loops over it auto-vectorise; Matrix3Xd columns (x, y, z interleaved) do not.
struct Soa {
  const double* s[3];
  const double* d[3];
  int n;
};

// r2[j] = |d_j - (A s_j + t)|^2 for j in [begin, end); returns how many are below tau2.
FLIP_VECTOR_CLONES
int residuals(const Soa& p, const Eigen::Matrix3d& a, const Eigen::Vector3d& t, double tau2,
              int begin, int end, double* r2) {
  const double a00 = a(0, 0), a01 = a(0, 1), a02 = a(0, 2), a10 = a(1, 0), a11 = a(1, 1);
  const double a12 = a(1, 2), a20 = a(2, 0), a21 = a(2, 1), a22 = a(2, 2);
  const double tx = t.x(), ty = t.y(), tz = t.z();
  const double *sx = p.s[0], *sy = p.s[1], *sz = p.s[2];
  const double *dx = p.d[0], *dy = p.d[1], *dz = p.d[2];
  std::uint64_t inliers = 0;
  for (int j = begin; j < end; ++j) {
    const double ex = dx[j] - (a00 * sx[j] + a01 * sy[j] + a02 * sz[j] + tx);
    const double ey = dy[j] - (a10 * sx[j] + a11 * sy[j] + a12 * sz[j] + ty);
    const double ez = dz[j] - (a20 * sx[j] + a21 * sy[j] + a22 * sz[j] + tz);
    const double e = ex * ex + ey * ey + ez * ez;
    r2[j] = e;
    // Sign bit of e - tau2, i.e. e < tau2 for finite e: unlike a bool, this keeps the loop
    // vectorisable (GCC 12 does not vectorise a compare-and-count on doubles).
    inliers += std::bit_cast<std::uint64_t>(e - tau2) >> 63;
  }
  return static_cast<int>(inliers);
}

// Scores t on all points in chunks, writing r2; gives up (returns -1) as soon as more than
// max_outliers points are outliers, because the hypothesis can then no longer win.
int countInliers(const Soa& p, const Sim3& t, double tau2, int max_outliers, double* r2) {
  constexpr int kChunk = 256;
  const Eigen::Matrix3d a = t.scale * t.rotation;
  int outliers = 0;
  for (int begin = 0; begin < p.n; begin += kChunk) {
    const int end = std::min(p.n, begin + kChunk);
    outliers += (end - begin) - residuals(p, a, t.translation, tau2, begin, end, r2);
    if (outliers > max_outliers) return -1;
  }
  return p.n - outliers;
}

// MSAC cost sum_j min(r2_j, tau2), only needed to break ties in the inlier count.
double msacCost(const double* r2, int n, double tau2) {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    for (int k = 0; k < 4; ++k) acc[k] += std::min(r2[j + k], tau2);
  }
  for (; j < n; ++j) acc[0] += std::min(r2[j], tau2);
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

// Indices with r2 < tau2 into inliers (capacity reserved); returns their sum of r2.
double collectInliers(const double* r2, int n, double tau2, std::vector<int>& inliers) {
  inliers.resize(n);
  int count = 0;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    inliers[count] = j;
    const bool in = r2[j] < tau2;
    sum += in ? r2[j] : 0.0;
    count += in ? 1 : 0;
  }
  inliers.resize(count);
  return sum;
}

// Moments over an index set in one pass, about the first listed point (keeps the sums small).
Moments indexedMoments(const Soa& p, const std::vector<int>& idx) {
  Moments m;
  m.n = static_cast<int>(idx.size());
  const int r = idx[0];
  const Eigen::Vector3d rx(p.s[0][r], p.s[1][r], p.s[2][r]);
  const Eigen::Vector3d ry(p.d[0][r], p.d[1][r], p.d[2][r]);
  Eigen::Vector3d sx = Eigen::Vector3d::Zero();
  Eigen::Vector3d sy = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sxy = Eigen::Matrix3d::Zero();
  double sxx = 0.0;
  for (const int j : idx) {
    const Eigen::Vector3d x = Eigen::Vector3d(p.s[0][j], p.s[1][j], p.s[2][j]) - rx;
    const Eigen::Vector3d y = Eigen::Vector3d(p.d[0][j], p.d[1][j], p.d[2][j]) - ry;
    sx += x;
    sy += y;
    sxy.noalias() += y * x.transpose();
    sxx += x.squaredNorm();
  }
  const Eigen::Vector3d mx = sx / m.n;
  const Eigen::Vector3d my = sy / m.n;
  m.mean_x = rx + mx;
  m.mean_y = ry + my;
  m.sxy = sxy - m.n * (my * mx.transpose());
  m.sum_xx = sxx - m.n * mx.squaredNorm();
  return m;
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

// k = log(1 - p) / log(1 - w^3) for inlier fraction w, with 1 - w^3 clamped away from 0 and 1.
double requiredIterations(double w, double confidence) {
  constexpr double kEps = 1e-12;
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

bool isValid(const Sim3RansacParams& p) {
  return p.inlier_threshold_m > 0.0 && p.confidence > 0.0 && p.confidence < 1.0 &&
         p.min_inlier_ratio >= 0.0 && p.min_inlier_ratio < 1.0 && p.max_iterations >= 1 &&
         p.min_inliers >= 3 && p.min_scale > 0.0 && p.max_scale > p.min_scale &&
         p.min_sample_distance_m >= 0.0 && p.min_sample_area_m2 >= 0.0 &&
         p.refine_iterations >= 0 && std::isfinite(p.max_scale);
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

Sim3Estimate ransacSim3(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                        const Sim3RansacParams& params, const Sim3* warm_start) {
  Sim3Ransac ransac(params);
  return ransac.estimate(src, dst, warm_start);
}

const Sim3Estimate& Sim3Ransac::estimate(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                                         const Sim3* warm_start, bool reseed) {
  Sim3Estimate& r = result_;
  r.transform = Sim3{};
  r.inliers.clear();
  r.iterations = 0;
  r.degenerate_samples = 0;
  r.rms_inlier_residual_m = 0.0;
  r.status = checkSizes(src, dst);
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
  soa_.resize(6 * static_cast<std::size_t>(n));
  r2_.resize(n);
  r2_best_.resize(n);
  if (!copyFinite(src, soa_.data()) || !copyFinite(dst, soa_.data() + 3 * n)) {
    r.status = Sim3Status::kNonFinite;
    return r;
  }
  const double* base = soa_.data();
  const Soa p{{base, base + n, base + 2 * n}, {base + 3 * n, base + 4 * n, base + 5 * n}, n};

  // Steps 2-5 of algorithms.md 5.2: hypotheses, scoring, adaptive iteration count. The residuals
  // of the best hypothesis are kept (r2_best_) for the tie-break and the first classification.
  int best_inliers = -1;
  double best_cost = std::numeric_limits<double>::quiet_NaN();  // computed on a tie only
  Sim3 best_model;
  bool any_sample = false;  // a non-degenerate sample (or a warm start) was drawn
  // Adaptive count from the best inlier fraction so far, never below the wanted minimum fraction.
  const double needed_at_min =
      params_.min_inlier_ratio > 0.0
          ? requiredIterations(params_.min_inlier_ratio, params_.confidence)
          : static_cast<double>(params_.max_iterations);
  double needed = needed_at_min;
  const auto consider = [&](const Sim3& h) {
    any_sample = true;
    if (!usableHypothesis(h, params_)) return;
    const int max_outliers = best_inliers >= 0 ? n - best_inliers : n;
    const int inliers = countInliers(p, h, tau2, max_outliers, r2_.data());
    if (inliers < 0) return;  // strictly fewer inliers than the best
    if (inliers == best_inliers) {
      if (std::isnan(best_cost)) best_cost = msacCost(r2_best_.data(), n, tau2);
      const double cost = msacCost(r2_.data(), n, tau2);
      if (!(cost < best_cost)) return;
      best_cost = cost;
    } else {
      needed = std::min(needed_at_min,
                        requiredIterations(static_cast<double>(inliers) / n, params_.confidence));
      best_cost = std::numeric_limits<double>::quiet_NaN();
    }
    best_inliers = inliers;
    best_model = h;
    std::swap(r2_, r2_best_);
  };
  if (warm_start != nullptr) {
    ++r.iterations;
    consider(*warm_start);
  }
  if (reseed) rng_.seed(params_.seed);
  int idx[3];
  while (r.iterations < params_.max_iterations && r.iterations < needed) {
    ++r.iterations;
    drawSample(rng_, n, idx);
    if (sampleIsDegenerate(src, idx, d2, params_.min_sample_area_m2) ||
        sampleIsDegenerate(dst, idx, d2, params_.min_sample_area_m2)) {
      ++r.degenerate_samples;
      continue;
    }
    Eigen::Matrix3d sample_src;
    Eigen::Matrix3d sample_dst;
    for (int k = 0; k < 3; ++k) {
      sample_src.col(k) = src.col(idx[k]);
      sample_dst.col(k) = dst.col(idx[k]);
    }
    const UmeyamaResult h = umeyamaThreePoints(sample_src, sample_dst);
    if (h.status == Sim3Status::kOk) consider(h.transform);
  }
  const double wanted = std::max<double>(params_.min_inliers, params_.min_inlier_ratio * n);
  if (best_inliers < wanted) {
    r.status = any_sample ? Sim3Status::kNoConsensus : Sim3Status::kDegenerate;
    if (best_inliers >= 0) r.transform = best_model;
    return r;
  }

  // Step 6: least-squares refit on the inliers, then re-classify and refit until stable.
  Sim3 model = best_model;
  double sum_r2 = collectInliers(r2_best_.data(), n, tau2, scratch_);
  for (int pass = 0; pass <= params_.refine_iterations; ++pass) {
    Sim3 fit;
    solveMoments(indexedMoments(p, scratch_), true, false, fit);
    if (!usableHypothesis(fit, params_)) break;
    countInliers(p, fit, tau2, n, r2_.data());
    const double fit_r2 = collectInliers(r2_.data(), n, tau2, r.inliers);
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
