// Sim(3) registration with known correspondences: closed-form Umeyama (with scale, reflection-safe)
// and RANSAC around it (FLIP paper Eq. 9, Table I). Direction: desired -> current, y ~ s R x + t,
// so residuals and the inlier threshold are in world metres: the paper's Eq. 9 maps current ->
// desired but Eq. 10 applies the result to desired points, so this direction makes both hold.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <vector>

namespace flip::planning {

struct Sim3 {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const {
    return scale * (rotation * x) + translation;
  }
  Eigen::Matrix3Xd apply(const Eigen::Matrix3Xd& x) const {
    return (scale * rotation * x).colwise() + translation;
  }
};

enum class Sim3Status {
  kOk,
  kTooFewPoints,  // fewer than 3 correspondences
  kSizeMismatch,  // src and dst have different column counts
  kNonFinite,     // NaN or infinity in the input
  kDegenerate,    // points (nearly) coincident or collinear in src or dst: rotation undetermined
  kNoConsensus,   // RANSAC found no hypothesis with at least min_inliers inliers
  kInvalidParameters,  // a Sim3RansacParams field is out of range (see its comment)
};
const char* toString(Sim3Status status);

struct UmeyamaResult {
  Sim3Status status = Sim3Status::kTooFewPoints;
  Sim3 transform;
};

// Least-squares Sim(3) mapping src columns onto dst columns: min sum ||dst_j - (s R src_j + t)||^2.
// Reflection-safe (det(U) det(V) correction). With with_scale = false, s = 1.
// kDegenerate (coincident or collinear src or dst) still carries a least-squares minimiser, which
// is not unique then: coincident src gives s = 1, R = I, t = centroid(dst) - centroid(src).
UmeyamaResult umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                      bool with_scale = true);

// Umeyama for exactly three correspondences (columns), the RANSAC minimal sample, in closed form
// without an SVD: both triangles are planar, so the problem reduces to the best 2D rotation
// between their planes. Same transform as umeyama() on those points, up to rounding;
// kDegenerate when either triangle is (nearly) collinear, kNonFinite for NaN or infinity.
UmeyamaResult umeyamaThreePoints(const Eigen::Matrix3d& src, const Eigen::Matrix3d& dst);

// The paper's Eq. 6 objective, min sum_j ||dst_j - (s R src_j + t)|| (unsquared: robust to a
// few outliers), by iteratively reweighted Umeyama from the least-squares fit; each step never
// increases the objective. Statuses as umeyama(). For when RANSAC finds no consensus.
UmeyamaResult robustSim3(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                         int iterations = 20);

struct Sim3RansacParams {
  // tau_ran (Table I): a residual below this is an inlier, metres (world, desired -> current).
  // Raise it with noisy tracking; it must stay below the smallest outlier offset to reject.
  double inlier_threshold_m = 0.15;
  // p_ran (Table I): wanted probability of drawing at least one all-inlier sample.
  double confidence = 0.99;
  // k_ran (Table I): hard cap on hypotheses per call (bounds the time with many outliers).
  int max_iterations = 1000;
  // A consensus needs at least this many inliers (>= 3). Any 3 points fit some Sim(3) exactly,
  // so a consensus of 3 says nothing: the default wants one more point to agree. OFPS, which
  // screens its input itself (OfpsParams::min_agents), takes 3.
  int min_inliers = 4;
  // Smallest inlier fraction the caller would accept, in [0, 1): a smaller best consensus gives
  // kNoConsensus, and the adaptive count never exceeds log(1 - p) / log(1 - r^3) (r = 0.3 -> 169),
  // by when a consensus that large would have been sampled with probability p. 0 leaves only
  // min_inliers and max_iterations. OFPS sets it from OfpsParams::min_inlier_fraction.
  double min_inlier_ratio = 0.0;
  // Hypotheses with a scale outside [min_scale, max_scale] are rejected; widen for formations
  // that are meant to shrink or grow a lot.
  double min_scale = 0.2;
  double max_scale = 5.0;
  // Degenerate-sample test, applied in both clouds and relative to each cloud's spread s (the RMS
  // distance of its points to their centroid), so it holds for formations of any size: every
  // pairwise distance must exceed min_sample_distance_ratio x s and the triangle's area
  // min_sample_area_ratio x s^2. Raise them to refuse thinner triangles.
  double min_sample_distance_ratio = 1e-3;
  double min_sample_area_ratio = 1e-4;
  // Re-classify + refit passes after the first refit on the best hypothesis' inliers (stops early
  // when the inlier set is stable); 0 = one refit only.
  int refine_iterations = 2;
  // Deterministic sampling: the same inputs and seed give the same result.
  std::uint64_t seed = 0;
};

struct Sim3Estimate {
  Sim3Status status = Sim3Status::kTooFewPoints;
  Sim3 transform;            // final refit on the inliers
  std::vector<int> inliers;  // column indices into src/dst
  int iterations = 0;        // hypotheses drawn (including a tried warm start)
  int degenerate_samples = 0;
  double rms_inlier_residual_m = 0.0;
};

// RANSAC Sim(3): minimal 3-point samples, degenerate samples rejected in both clouds, MSAC-style
// tie-break, adaptive iteration count k = log(1-p)/log(1-w^3), final Umeyama refit on inliers.
// A warm start (e.g. the previous time stamp's model) is scored first when given.
// True when every field is in range (ransacSim3 returns kInvalidParameters otherwise).
bool isValid(const Sim3RansacParams& params);

// kInvalidParameters: threshold <= 0, confidence outside (0, 1), max_iterations < 1,
// min_inliers < 3, min_inlier_ratio outside [0, 1), scale bounds not 0 < min_scale < max_scale,
// negative sample tolerances.
Sim3Estimate ransacSim3(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                        const Sim3RansacParams& params, const Sim3* warm_start = nullptr);

// The same estimator with its buffers kept between calls, for repeated registrations (OFPS runs
// one per time stamp): after the first calls of a given size, estimate() does not allocate.
class Sim3Ransac {
 public:
  explicit Sim3Ransac(const Sim3RansacParams& params = {}) : params_(params) {}
  const Sim3RansacParams& params() const { return params_; }
  void setParams(const Sim3RansacParams& params) { params_ = params; }
  void setSeed(std::uint64_t seed) { params_.seed = seed; }

  // Same contract as ransacSim3(); the result is valid until the next call. With reseed (the
  // default) the RNG restarts from params.seed, so the call is deterministic on its own; without,
  // it continues the previous call's stream (a sequence of calls is deterministic as a whole, and
  // the 2.5 KB mt19937_64 state is not rebuilt per call).
  const Sim3Estimate& estimate(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                               const Sim3* warm_start = nullptr, bool reseed = true);

 private:
  Sim3RansacParams params_;
  Sim3Estimate result_;
  std::vector<int> scratch_;     // inlier indices of the current model
  std::vector<double> soa_;      // src x, y, z then dst x, y, z, each contiguous (6 n)
  std::vector<double> r2_;       // squared residuals of the hypothesis being scored
  std::vector<double> r2_best_;  // squared residuals of the best hypothesis so far
  std::mt19937_64 rng_;
};

}  // namespace flip::planning
