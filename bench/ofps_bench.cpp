// flip_bench ofps: OFPS (prediction + per-stamp RANSAC) for one agent among N whose neighbours fly
// a random formation under a known time-varying Sim(3) as real quintic trajectories; a share of
// them are outliers (frozen or drifting at wrong places). Times computeOfps() only.
#include "bench_util.hpp"
#include "benchmarks.hpp"

#include "flip/planning/ofps.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace flip::bench {
namespace {

using planning::Coefficients;
using planning::Neighbor;
using planning::OfpsParams;
using planning::OfpsResult;
using planning::OfpsState;
using planning::PredictionRule;
using planning::Sim3;
using planning::Trajectory;

constexpr double kT0 = 100.0;           // first stamp, absolute s
constexpr double kStampDt = 0.1;        // stamp spacing, s
constexpr double kPieceDuration = 0.5;  // s per quintic piece
constexpr double kMinOutlierGap = 0.5;  // m: outliers stay this far from their true spot

// Desired -> world: s(t) = s0 + s1 (t - kT0), fixed R, translation moving at constant velocity.
// Every agent's true motion is then linear in t, so quintic pieces represent it exactly.
struct Truth {
  double s0 = 1.0;
  double s1 = 0.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();

  Sim3 at(double t) const {
    Sim3 s;
    s.scale = s0 + s1 * (t - kT0);
    s.rotation = rotation;
    s.translation = t0 + velocity * (t - kT0);
    return s;
  }
  Eigen::Vector3d position(const Eigen::Vector3d& x, double t) const { return at(t).apply(x); }
  Eigen::Vector3d velocityOf(const Eigen::Vector3d& x) const {
    return s1 * (rotation * x) + velocity;
  }
};

// Constant-velocity trajectory from p_start at t_start, long enough to cover t_end.
Trajectory linearTrajectory(const Eigen::Vector3d& p_start, const Eigen::Vector3d& v,
                            double t_start, double t_end) {
  const int pieces = static_cast<int>(std::ceil((t_end - t_start) / kPieceDuration)) + 1;
  Coefficients c = Coefficients::Zero(6 * pieces, 3);
  for (int i = 0; i < pieces; ++i) {
    c.row(6 * i) = (p_start + v * (i * kPieceDuration)).transpose();
    c.row(6 * i + 1) = v.transpose();
  }
  return Trajectory(t_start, Eigen::VectorXd::Constant(pieces, kPieceDuration), c);
}

struct Scenario {
  Eigen::Matrix3Xd desired;
  Truth truth;
  std::vector<Trajectory> trajectories;  // by slot
  std::vector<int> inlier_slots;         // agents that fly the formation (candidates for "self")
  std::vector<double> stamps;
  int outliers = 0;
};

Scenario makeScenario(int agents, int stamps, double outlier_ratio, double noise_m,
                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario sc;
  const double half_side = std::cbrt(static_cast<double>(agents));  // about 2 m between agents
  sc.desired.resize(3, agents);
  for (int j = 0; j < agents; ++j)
    sc.desired.col(j) = half_side * Eigen::Vector3d(u(rng), u(rng), u(rng));
  sc.truth.s0 = 1.0 + 0.2 * u(rng);
  sc.truth.s1 = 0.05 * u(rng);
  sc.truth.rotation =
      Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  sc.truth.t0 = 20.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  sc.truth.velocity = Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng));
  for (int m = 0; m < stamps; ++m) sc.stamps.push_back(kT0 + m * kStampDt);
  const double t_end = sc.stamps.back() + 1.0;

  std::vector<int> order(agents);
  for (int j = 0; j < agents; ++j) order[j] = j;
  std::shuffle(order.begin(), order.end(), rng);
  sc.outliers = static_cast<int>(std::lround(outlier_ratio * agents));
  std::vector<bool> is_outlier(agents, false);
  for (int k = 0; k < sc.outliers; ++k) is_outlier[order[k]] = true;

  std::uniform_real_distribution<double> broadcast_age(0.0, 0.9);
  std::uniform_real_distribution<double> offset(2.0, 10.0);
  std::normal_distribution<double> off_spot(0.0, noise_m > 0.0 ? noise_m : 1.0);
  sc.trajectories.reserve(agents);
  for (int j = 0; j < agents; ++j) {
    const Eigen::Vector3d x = sc.desired.col(j);
    const double t_start = kT0 - broadcast_age(rng);  // agents broadcast asynchronously
    if (!is_outlier[j]) {
      // Optionally off its formation spot by a constant N(0, noise_m^2) offset per axis.
      Eigen::Vector3d p = sc.truth.position(x, t_start);
      if (noise_m > 0.0) p += Eigen::Vector3d(off_spot(rng), off_spot(rng), off_spot(rng));
      sc.inlier_slots.push_back(j);
      sc.trajectories.push_back(linearTrajectory(p, sc.truth.velocityOf(x), t_start, t_end));
      continue;
    }
    // Outliers: frozen (even slots) or drifting, never within kMinOutlierGap of the true spot.
    for (;;) {
      const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d p = sc.truth.position(x, t_start) + offset(rng) * dir;
      const Eigen::Vector3d v =
          j % 2 == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(u(rng), u(rng), u(rng));
      Trajectory traj = linearTrajectory(p, v, t_start, t_end);
      bool gross = true;
      for (const double t : sc.stamps)
        gross = gross && (traj.positionAt(t) - sc.truth.position(x, t)).norm() > kMinOutlierGap;
      if (!gross) continue;
      sc.trajectories.push_back(std::move(traj));
      break;
    }
  }
  return sc;
}

void neighborsOf(const Scenario& sc, int self, std::vector<Neighbor>& out) {
  out.clear();
  for (int j = 0; j < static_cast<int>(sc.trajectories.size()); ++j) {
    if (j != self) out.push_back({j, &sc.trajectories[j]});
  }
}

}  // namespace

int runOfpsBench(int argc, char** argv) {
  Options opt(argc, argv, {"agents", "stamps", "outlier-ratio", "noise-m", "repeats", "seed"});
  const int agents = static_cast<int>(opt.integer("agents", 1000, 4, 100000));
  const int stamps = static_cast<int>(opt.integer("stamps", 20, 1, 1000));
  const double ratio = opt.real("outlier-ratio", 0.1, 0.0, 0.6);
  const double noise_m = opt.real("noise-m", 0.0, 0.0, 10.0);
  const int repeats = static_cast<int>(opt.integer("repeats", 200, 1, 1000000));
  const auto seed = static_cast<std::uint64_t>(opt.integer("seed", 1, 0, 1LL << 62));
  if (!opt.ok()) {
    std::fprintf(stderr, "flip_bench ofps: %s\n", opt.error().c_str());
    return 2;
  }
  const Scenario sc = makeScenario(agents, stamps, ratio, noise_m, seed);
  if (sc.inlier_slots.empty()) {
    std::fprintf(stderr, "flip_bench ofps: no inlier agent left\n");
    return 2;
  }
  const PredictionRule rule;
  const OfpsParams params;
  OfpsState state;
  std::vector<Neighbor> neighbors;

  // Warm-up (sizes the state's buffers), then the timed runs: each repeat is another inlier agent,
  // starting without a previous-cycle model (state.reset() keeps the buffers only).
  neighborsOf(sc, sc.inlier_slots[0], neighbors);
  for (int w = 0; w < 3; ++w) {
    (void)planning::computeOfps(sc.desired, sc.inlier_slots[0], neighbors, sc.stamps, rule, params,
                                &state);
  }
  Timings total;
  Timings cpu;
  Timings predict;
  double max_error = 0.0;
  long long iterations = 0;
  long long inliers = 0;
  int invalid_stamps = 0;
  int fallback_stamps = 0;
  planning::PredictedNeighbors prediction;
  const planning::NeighborFilter base_filter{agents, -1, params.validate_trajectories};
  for (int r = 0; r < repeats; ++r) {
    const int self = sc.inlier_slots[r % sc.inlier_slots.size()];
    neighborsOf(sc, self, neighbors);
    state.reset();
    const auto begin = Timings::Clock::now();
    const auto cpu_begin = threadCpuTime();
    const OfpsResult res =
        planning::computeOfps(sc.desired, self, neighbors, sc.stamps, rule, params, &state);
    cpu.add(threadCpuTime() - cpu_begin);
    total.add(Timings::Clock::now() - begin);

    planning::NeighborFilter filter = base_filter;
    filter.self_slot = self;
    const auto p_begin = Timings::Clock::now();
    planning::predictNeighbors(neighbors, sc.stamps, filter, prediction);
    predict.add(Timings::Clock::now() - p_begin);

    iterations += res.iterations;
    fallback_stamps += res.fallback_stamps;
    const Eigen::Vector3d x = sc.desired.col(self);
    for (const planning::OfpsStamp& s : res.stamps) {
      if (!s.valid) {
        ++invalid_stamps;
        continue;
      }
      inliers += s.inliers;
      max_error = std::max(max_error, (s.ofp - sc.truth.position(x, s.time)).norm());
    }
  }
  const double calls = repeats;
  JsonLine()
      .add("bench", std::string("ofps"))
      .add("agents", agents)
      .add("stamps", stamps)
      .add("outlier_ratio", ratio)
      .add("outliers", sc.outliers)
      .add("noise_m", noise_m)
      .add("repeats", repeats)
      .add("seed", static_cast<long long>(seed))
      .add("mean_ms", total.mean())
      .add("std_ms", total.stddev())
      .add("min_ms", total.min())
      .add("p50_ms", total.percentile(0.5))
      .add("max_ms", total.max())
      .add("cpu_mean_ms", cpu.mean())
      .add("cpu_p50_ms", cpu.percentile(0.5))
      .add("predict_mean_ms", predict.mean())
      .add("iterations_mean", iterations / calls)
      .add("iterations_per_stamp_mean", iterations / (calls * stamps))
      .add("inliers_per_stamp_mean", static_cast<double>(inliers) / (calls * stamps))
      .add("max_ofp_error_m", max_error)
      .add("fallback_stamps", fallback_stamps)
      .add("invalid_stamps", invalid_stamps)
      .print();
  return 0;
}

}  // namespace flip::bench
