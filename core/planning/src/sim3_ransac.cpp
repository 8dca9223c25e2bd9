// RANSAC Sim(3) (FLIP Eq. 9, docs/planner.md step 1): seeded 3-point samples rejected when
// degenerate in either cloud, structure-of-arrays scoring that vectorises, MSAC tie-break, adaptive
// count, warm start, refit and re-classification; no allocation per iteration.
#include "flip/planning/sim3.hpp"

#include "sim3_detail.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace flip::planning {

namespace {

using detail::checkSizes;
using detail::Moments;
using detail::solveMoments;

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

// True when the cloud lies on a line (second principal variance a vanishing fraction of the
// first): then only the line's direction, the scale along it and the translation are determined.
bool isCollinear(const Eigen::Matrix3Xd& c) {
  const Eigen::Vector3d mean = c.rowwise().mean();
  const Eigen::Matrix3Xd centred = c.colwise() - mean;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(centred * centred.transpose(), Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  return ev[2] > 0.0 && ev[1] <= 1e-8 * ev[2];
}

// The Sim(3) of a 2-point sample of a line: the scale and the smallest rotation that take the
// segment a-b of src onto that of dst (the roll about the line is left at zero).
Sim3 lineHypothesis(const Eigen::Vector3d& sa, const Eigen::Vector3d& sb, const Eigen::Vector3d& da,
                    const Eigen::Vector3d& db) {
  const Eigen::Vector3d u = sb - sa;
  const Eigen::Vector3d w = db - da;
  Sim3 h;
  h.scale = w.norm() / u.norm();
  h.rotation = Eigen::Quaterniond::FromTwoVectors(u, w).toRotationMatrix();
  h.translation = da - h.scale * (h.rotation * sa);
  return h;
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

bool isValid(const Sim3RansacParams& p) {
  return p.inlier_threshold_m > 0.0 && p.confidence > 0.0 && p.confidence < 1.0 &&
         p.min_inlier_ratio >= 0.0 && p.min_inlier_ratio < 1.0 && p.max_iterations >= 1 &&
         p.min_inliers >= 3 && p.min_scale > 0.0 && p.max_scale > p.min_scale &&
         p.min_sample_distance_ratio >= 0.0 && p.min_sample_area_ratio >= 0.0 &&
         p.refine_iterations >= 0 && std::isfinite(p.max_scale);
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
  // The degeneracy thresholds scale with each cloud's spread (mean squared distance to its
  // centroid), so the test means the same for a formation of centimetres or of kilometres.
  auto spread2 = [n](const Eigen::Matrix3Xd& c) {
    const Eigen::Vector3d mean = c.leftCols(n).rowwise().mean();
    return (c.leftCols(n).colwise() - mean).squaredNorm() / n;
  };
  const double src_s2 = spread2(src);
  const double dst_s2 = spread2(dst);
  const double dr2 = params_.min_sample_distance_ratio * params_.min_sample_distance_ratio;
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

  // The RANSAC loop proper: hypotheses, scoring, adaptive iteration count. The residuals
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
  // A line of agents: every 3-point sample is degenerate, but two points determine all of the
  // transform that the line determines (direction, scale, translation), so sample those.
  const bool line = isCollinear(src);
  int idx[3];
  while (line && r.iterations < params_.max_iterations && r.iterations < needed) {
    ++r.iterations;
    drawSample(rng_, n, idx);
    const Eigen::Vector3d u = src.col(idx[1]) - src.col(idx[0]);
    const Eigen::Vector3d w = dst.col(idx[1]) - dst.col(idx[0]);
    if (u.squaredNorm() <= dr2 * src_s2 || w.squaredNorm() <= dr2 * dst_s2) {
      ++r.degenerate_samples;
      continue;
    }
    consider(lineHypothesis(src.col(idx[0]), src.col(idx[1]), dst.col(idx[0]), dst.col(idx[1])));
  }
  while (!line && r.iterations < params_.max_iterations && r.iterations < needed) {
    ++r.iterations;
    drawSample(rng_, n, idx);
    if (sampleIsDegenerate(src, idx, dr2 * src_s2, params_.min_sample_area_ratio * src_s2) ||
        sampleIsDegenerate(dst, idx, dr2 * dst_s2, params_.min_sample_area_ratio * dst_s2)) {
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
