// Tests for OFPS: neighbours fly the desired formation under a known time-varying Sim(3), built as
// real quintic trajectories; outliers, stale and malformed neighbours, fallbacks and bad input.
#include "flip/planning/ofps.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <random>

namespace flip::planning {
namespace {

constexpr double kT0 = 10.0;  // absolute start time of every trajectory, s

// Desired -> world at absolute time t: scale, yaw and translation all change with time.
Sim3 motion(double t) {
  const double u = t - kT0;
  Sim3 s;
  s.scale = 1.5 + 0.1 * u;
  s.rotation = (Eigen::AngleAxisd(0.2 * u, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  s.translation = Eigen::Vector3d(1.0, 2.0, 3.0) + u * Eigen::Vector3d(0.5, -0.3, 0.1);
  return s;
}

// Quintic piece on [0, T] matching position, velocity, acceleration at both ends.
Eigen::Matrix<double, 6, 3> hermitePiece(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b,
                                         double T) {
  Eigen::Matrix<double, 6, 3> c;
  c.row(0) = a.col(0).transpose();
  c.row(1) = a.col(1).transpose();
  c.row(2) = 0.5 * a.col(2).transpose();
  Eigen::Matrix3d m;
  m << std::pow(T, 3), std::pow(T, 4), std::pow(T, 5), 3 * T * T, 4 * std::pow(T, 3),
      5 * std::pow(T, 4), 6 * T, 12 * T * T, 20 * std::pow(T, 3);
  Eigen::Matrix3d rhs;
  rhs.row(0) = (b.col(0) - a.col(0) - a.col(1) * T - 0.5 * a.col(2) * T * T).transpose();
  rhs.row(1) = (b.col(1) - a.col(1) - a.col(2) * T).transpose();
  rhs.row(2) = (b.col(2) - a.col(2)).transpose();
  c.bottomRows<3>() = m.partialPivLu().solve(rhs);
  return c;
}

// Trajectory through f(t) at kT0 + k * dt, k = 0..pieces (exact there), derivatives by differences.
Trajectory throughPoints(const std::function<Eigen::Vector3d(double)>& f, int pieces, double dt) {
  const double h = 1e-4;
  const auto state = [&](double t) {
    Eigen::Matrix3d s;
    s.col(0) = f(t);
    s.col(1) = (f(t + h) - f(t - h)) / (2 * h);
    s.col(2) = (f(t + h) - 2 * f(t) + f(t - h)) / (h * h);
    return s;
  };
  Coefficients c(6 * pieces, 3);
  for (int i = 0; i < pieces; ++i) {
    c.middleRows<6>(6 * i) = hermitePiece(state(kT0 + i * dt), state(kT0 + (i + 1) * dt), dt);
  }
  return Trajectory(kT0, Eigen::VectorXd::Constant(pieces, dt), c);
}

Eigen::Matrix3Xd randomFormation(int n, std::uint64_t seed) {
  std::mt19937_64 rng = flip_test::seededRng(seed);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  Eigen::Matrix3Xd x(3, n);
  for (int j = 0; j < n; ++j) x.col(j) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return x;
}

std::vector<double> stampTimes(int count, double dt, double t_begin = kT0) {
  std::vector<double> t(count);
  for (int m = 0; m < count; ++m) t[m] = t_begin + m * dt;
  return t;
}

// A swarm whose agents (all but self) fly the formation under motion(); storage keeps the
// trajectories alive while neighbors point at them.
struct Swarm {
  Eigen::Matrix3Xd desired;
  int self = 0;
  std::deque<Trajectory> storage;
  std::vector<Neighbor> neighbors;

  Swarm(int n, int self_slot, std::uint64_t seed)
      : desired(randomFormation(n, seed)), self(self_slot) {
    for (int j = 0; j < n; ++j) {
      if (j == self) continue;
      const Eigen::Vector3d x = desired.col(j);
      add(j, throughPoints([x](double t) { return motion(t).apply(x); }, 6, 0.5));
    }
  }
  void add(int slot, Trajectory trajectory) {
    storage.push_back(std::move(trajectory));
    neighbors.push_back({slot, &storage.back()});
  }
  // Replaces slot's trajectory (e.g. by a frozen or stale one).
  void replace(int slot, Trajectory trajectory) {
    storage.push_back(std::move(trajectory));
    for (Neighbor& nb : neighbors) {
      if (nb.slot == slot) nb.trajectory = &storage.back();
    }
  }
  Eigen::Vector3d truth(double t) const {
    const Eigen::Vector3d x = desired.col(self);
    return motion(t).apply(x);
  }
};

Trajectory hovering(const Eigen::Vector3d& p, double start = kT0, double duration = 3.0) {
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  return Trajectory(start, Eigen::VectorXd::Constant(1, duration), c);
}

OfpsResult run(const Swarm& s, const std::vector<double>& stamps, const OfpsParams& params = {},
               OfpsState* state = nullptr) {
  return computeOfps(s.desired, s.self, s.neighbors, stamps, PredictionRule{}, params, state);
}

TEST(OfpsTest, MovedAndScaledFormationGivesTheMovedOwnDesiredPosition) {
  const Swarm s(20, 4, 1);
  const std::vector<double> stamps = stampTimes(11, 0.25);
  const OfpsResult r = run(s, stamps);
  ASSERT_EQ(r.status, OfpsStatus::kOk);
  ASSERT_EQ(r.stamps.size(), stamps.size());
  EXPECT_EQ(r.usable_agents, 19);
  EXPECT_EQ(r.registered_stamps, 11);
  for (const OfpsStamp& st : r.stamps) {
    ASSERT_TRUE(st.valid);
    EXPECT_EQ(st.status, OfpsStampStatus::kRegistered);
    EXPECT_EQ(st.inliers, 19);
    EXPECT_LT((st.ofp - s.truth(st.time)).norm(), 1e-6) << "t = " << st.time;
    EXPECT_NEAR(st.transform.scale, motion(st.time).scale, 1e-6);
  }
}

TEST(OfpsTest, TwoFrozenOutliersDoNotMoveTheTargets) {
  Swarm s(20, 0, 2);
  for (const int slot : {3, 11}) {
    const Eigen::Vector3d x = s.desired.col(slot);
    s.replace(slot, hovering(motion(kT0).apply(x) + Eigen::Vector3d(3.0, 0.0, 0.0)));
  }
  const OfpsResult r = run(s, stampTimes(11, 0.25));
  ASSERT_EQ(r.status, OfpsStatus::kOk);
  for (const OfpsStamp& st : r.stamps) {
    ASSERT_EQ(st.status, OfpsStampStatus::kRegistered);
    EXPECT_EQ(st.usable, 19);
    EXPECT_EQ(st.inliers, 17);
    EXPECT_LT((st.ofp - s.truth(st.time)).norm(), 1e-6) << "t = " << st.time;
  }
}

TEST(OfpsTest, TwoNeighboursFallBackToCentroidTranslation) {
  const Swarm s(3, 1, 3);
  const std::vector<double> stamps = stampTimes(5, 0.25);
  const OfpsResult cold = run(s, stamps);
  ASSERT_EQ(cold.status, OfpsStatus::kOk);
  EXPECT_EQ(cold.registered_stamps, 0);
  EXPECT_EQ(cold.fallback_stamps, 5);
  for (const OfpsStamp& st : cold.stamps) {
    ASSERT_TRUE(st.valid);
    EXPECT_EQ(st.status, OfpsStampStatus::kFallbackTranslation);
    EXPECT_EQ(st.usable, 2);
    // No prior: s = 1, R = I, centroid of slots 0 and 2 moved onto their predicted centroid.
    const Eigen::Vector3d world_centroid =
        0.5 * (motion(st.time).apply(Eigen::Vector3d(s.desired.col(0))) +
               motion(st.time).apply(Eigen::Vector3d(s.desired.col(2))));
    const Eigen::Vector3d desired_centroid = 0.5 * (s.desired.col(0) + s.desired.col(2));
    const Eigen::Vector3d expected = s.desired.col(1) - desired_centroid + world_centroid;
    EXPECT_LT((st.ofp - expected).norm(), 1e-6);
  }
  // With the true model of the previous cycle, the translation fallback keeps its R and s.
  OfpsState state;
  state.model_times = {kT0};
  state.models = {motion(kT0)};
  const OfpsResult warm = run(s, {kT0}, OfpsParams{}, &state);
  EXPECT_EQ(warm.stamps[0].status, OfpsStampStatus::kFallbackTranslation);
  EXPECT_LT((warm.stamps[0].ofp - s.truth(kT0)).norm(), 1e-6);
}

TEST(OfpsTest, HoldAndNoneFallbacksBehaveAsDocumented) {
  const Swarm s(3, 0, 4);
  OfpsParams params;
  params.fallback = OfpsFallback::kHoldModel;
  const OfpsResult cold = run(s, stampTimes(3, 0.5), params);
  for (const OfpsStamp& st : cold.stamps) EXPECT_FALSE(st.valid);
  OfpsState state;
  state.model_times = {kT0};
  state.models = {motion(kT0)};
  const OfpsResult held = run(s, stampTimes(3, 0.5), params, &state);
  for (const OfpsStamp& st : held.stamps) {
    ASSERT_EQ(st.status, OfpsStampStatus::kFallbackHold);
    EXPECT_LT((st.ofp - s.truth(kT0)).norm(), 1e-9);
  }
  params.fallback = OfpsFallback::kNone;
  const OfpsResult none = run(s, stampTimes(3, 0.5), params, &state);
  for (const OfpsStamp& st : none.stamps) {
    EXPECT_FALSE(st.valid);
    EXPECT_EQ(st.status, OfpsStampStatus::kNoTarget);
  }
}

TEST(OfpsTest, NoNeighboursGiveNoTarget) {
  Swarm s(5, 2, 5);
  s.neighbors.clear();
  const OfpsResult r = run(s, stampTimes(3, 0.5));
  ASSERT_EQ(r.status, OfpsStatus::kOk);
  for (const OfpsStamp& st : r.stamps) {
    EXPECT_FALSE(st.valid);
    EXPECT_EQ(st.status, OfpsStampStatus::kNoTarget);
  }
}

TEST(OfpsTest, StaleNeighboursAreExcluded) {
  Swarm s(15, 7, 6);
  // Slot 2 broadcast long ago (older than max_age at the planning time, the first stamp) from a
  // wrong place: left out of the whole cycle. Slot 9's last trajectory starts 2.5 s before the
  // planning time: still fresh, so it is predicted (held at its end) over the whole horizon and
  // RANSAC has to reject it as an outlier.
  s.replace(2, hovering(Eigen::Vector3d(50.0, 0.0, 0.0), kT0 - 10.0));
  s.replace(9, hovering(Eigen::Vector3d(-50.0, 0.0, 0.0), kT0 - 2.5, 1.0));
  const OfpsResult r = run(s, stampTimes(9, 0.25));
  ASSERT_EQ(r.status, OfpsStatus::kOk);
  EXPECT_EQ(r.usable_agents, 13);
  EXPECT_EQ(r.screening.stale, 1);
  for (const OfpsStamp& st : r.stamps) {
    EXPECT_EQ(st.usable, 13) << "t = " << st.time;
    EXPECT_EQ(st.inliers, 12);
    EXPECT_LT((st.ofp - s.truth(st.time)).norm(), 1e-6);
  }
}

TEST(OfpsTest, IgnoresAndCountsBadNeighbourEntries) {
  Swarm s(12, 5, 7);
  s.add(5, hovering(Eigen::Vector3d(9.0, 9.0, 9.0)));   // own slot
  s.add(12, hovering(Eigen::Vector3d(9.0, 9.0, 9.0)));  // outside the formation
  s.add(-1, hovering(Eigen::Vector3d(9.0, 9.0, 9.0)));  // outside the formation
  s.add(3, hovering(Eigen::Vector3d(9.0, 9.0, 9.0)));   // duplicate of slot 3
  s.neighbors.push_back({6, nullptr});                  // duplicate, null
  Coefficients nan_coeffs = Coefficients::Zero(6, 3);
  nan_coeffs(0, 0) = std::numeric_limits<double>::quiet_NaN();
  Swarm broken(12, 5, 7);
  broken.replace(8, Trajectory(kT0, Eigen::VectorXd::Ones(1), nan_coeffs));
  const OfpsResult r = run(s, stampTimes(4, 0.5));
  ASSERT_EQ(r.status, OfpsStatus::kOk);
  EXPECT_EQ(r.screening.self, 1);
  EXPECT_EQ(r.screening.bad_slot, 2);
  EXPECT_EQ(r.screening.duplicate, 2);
  EXPECT_EQ(r.screening.candidates, 11);
  for (const OfpsStamp& st : r.stamps) EXPECT_LT((st.ofp - s.truth(st.time)).norm(), 1e-6);

  // By default a NaN coefficient is caught where it matters: the prediction is dropped.
  const OfpsResult b = run(broken, stampTimes(4, 0.5));
  EXPECT_EQ(b.screening.invalid, 0);
  EXPECT_EQ(b.usable_agents, 10);
  for (const OfpsStamp& st : b.stamps) EXPECT_LT((st.ofp - broken.truth(st.time)).norm(), 1e-6);
  OfpsParams checked;
  checked.validate_trajectories = true;  // full Trajectory::check() at screening
  const OfpsResult c = run(broken, stampTimes(4, 0.5), checked);
  EXPECT_EQ(c.screening.invalid, 1);
  EXPECT_EQ(c.usable_agents, 10);
  // A trajectory whose coefficient rows do not match its pieces is always rejected.
  broken.replace(9, Trajectory(kT0, Eigen::VectorXd::Ones(2), Coefficients::Zero(6, 3)));
  EXPECT_EQ(run(broken, stampTimes(4, 0.5)).screening.invalid, 1);
}

TEST(OfpsTest, FirstStampIsWarmStartedFromThePreviousCycle) {
  const Swarm s(10, 0, 8);
  OfpsParams params;
  params.ransac.min_sample_area_ratio =
      1e9;                         // every sample degenerate: only warm starts can register
  params.robust_fallback = false;  // (the robust fit would be exact here)
  const OfpsResult cold = run(s, {kT0}, params);
  EXPECT_EQ(cold.stamps[0].status, OfpsStampStatus::kFallbackTranslation);
  OfpsState state;
  state.model_times = {kT0 - 1.0, kT0 + 0.1, kT0 + 5.0};
  state.models = {motion(kT0 + 3.0), motion(kT0), motion(kT0 + 3.0)};  // nearest in time is right
  const OfpsResult warm = run(s, {kT0}, params, &state);
  ASSERT_EQ(warm.stamps[0].status, OfpsStampStatus::kRegistered);
  EXPECT_EQ(warm.stamps[0].iterations, 1);  // the warm start explains every neighbour: k < 1
  EXPECT_LT((warm.stamps[0].ofp - s.truth(kT0)).norm(), 1e-6);
  ASSERT_EQ(state.models.size(), 1u);
  EXPECT_EQ(state.model_times[0], kT0);
}

TEST(OfpsTest, CarriesTheModelAcrossStampsAndCycles) {
  // A hovering swarm, and samples that are all rejected: a stamp can only register through its
  // warm start, the previous stamp's model (the previous cycle's for the first stamp).
  Swarm s(30, 3, 9);
  for (int j = 0; j < 30; ++j) {
    if (j != 3) s.replace(j, hovering(motion(kT0).apply(Eigen::Vector3d(s.desired.col(j)))));
  }
  OfpsParams params;
  params.ransac.min_sample_area_ratio = 1e9;
  params.robust_fallback = false;
  OfpsState state;
  state.model_times = {kT0};
  state.models = {motion(kT0)};
  const OfpsResult first = run(s, stampTimes(6, 0.2), params, &state);
  EXPECT_EQ(first.registered_stamps, 6);
  for (const OfpsStamp& st : first.stamps) EXPECT_EQ(st.iterations, 1);
  EXPECT_EQ(state.models.size(), 6u);
  const OfpsResult second = run(s, stampTimes(6, 0.2, kT0 + 0.2), params, &state);
  EXPECT_EQ(second.registered_stamps, 6);
  for (const OfpsStamp& st : second.stamps) EXPECT_LT((st.ofp - s.truth(kT0)).norm(), 1e-6);
  state.reset();
  const OfpsResult cold = run(s, stampTimes(6, 0.2), params, &state);
  EXPECT_EQ(cold.registered_stamps, 0);
}

TEST(OfpsTest, OutOfFormationSwarmFallsBackWithinTheIterationBound) {
  Swarm s(20, 0, 13);
  std::mt19937_64 rng = flip_test::seededRng(5);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int slot = 1; slot < 20; ++slot) {
    s.replace(slot, hovering(Eigen::Vector3d(u(rng), u(rng), u(rng))));
  }
  const OfpsResult r = run(s, stampTimes(5, 0.25));
  ASSERT_EQ(r.status, OfpsStatus::kOk);
  EXPECT_EQ(r.registered_stamps, 0);
  // RANSAC stops once a 30 % consensus would have been found with p = 0.99: 169 hypotheses.
  for (const OfpsStamp& st : r.stamps) {
    EXPECT_EQ(st.status, OfpsStampStatus::kFallbackRobust);
    EXPECT_LE(st.iterations, 169);
    EXPECT_GE(st.iterations, 168);
  }
}

TEST(OfpsTest, LooseFormationUsesTheRobustFit) {
  // Every neighbour 0.3 m (per axis, sd) off its spot: no 0.15 m consensus, but the Eq. 6 fit over
  // all of them still puts the target near the truth; the translation fallback (no prior: R = I,
  // s = 1) does not.
  Swarm s(20, 0, 14);
  std::mt19937_64 rng = flip_test::seededRng(6);
  std::normal_distribution<double> off(0.0, 0.3);
  for (int slot = 1; slot < 20; ++slot) {
    const Eigen::Vector3d x = s.desired.col(slot);
    const Eigen::Vector3d d(off(rng), off(rng), off(rng));
    // Explicit return type: `apply(x) + d` alone would be an Eigen expression over a temporary.
    const auto f = [x, d](double t) -> Eigen::Vector3d { return motion(t).apply(x) + d; };
    s.replace(slot, throughPoints(f, 6, 0.5));
  }
  const OfpsResult robust = run(s, stampTimes(5, 0.25));
  OfpsParams plain;
  plain.robust_fallback = false;
  const OfpsResult translated = run(s, stampTimes(5, 0.25), plain);
  for (std::size_t m = 0; m < robust.stamps.size(); ++m) {
    const OfpsStamp& st = robust.stamps[m];
    EXPECT_EQ(st.status, OfpsStampStatus::kFallbackRobust);
    EXPECT_LT((st.ofp - s.truth(st.time)).norm(), 0.5);
    EXPECT_EQ(translated.stamps[m].status, OfpsStampStatus::kFallbackTranslation);
    EXPECT_GT((translated.stamps[m].ofp - s.truth(st.time)).norm(), 1.0);
  }
}

TEST(OfpsTest, IsDeterministic) {
  Swarm s(40, 0, 10);
  std::mt19937_64 rng = flip_test::seededRng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int slot = 1; slot <= 12; ++slot)
    s.replace(slot, hovering(Eigen::Vector3d(u(rng), u(rng), u(rng))));
  const OfpsResult a = run(s, stampTimes(8, 0.25));
  const OfpsResult b = run(s, stampTimes(8, 0.25));
  ASSERT_EQ(a.stamps.size(), b.stamps.size());
  EXPECT_EQ(a.iterations, b.iterations);
  for (std::size_t m = 0; m < a.stamps.size(); ++m) {
    EXPECT_EQ(a.stamps[m].ofp, b.stamps[m].ofp);
    EXPECT_EQ(a.stamps[m].inliers, 27);
    EXPECT_LT((a.stamps[m].ofp - s.truth(a.stamps[m].time)).norm(), 1e-6);
  }
}

TEST(OfpsTest, RejectsBadInputWithAStatus) {
  const Swarm s(6, 1, 11);
  const std::vector<double> stamps = stampTimes(3, 0.5);
  const PredictionRule rule;
  Eigen::Matrix3Xd bad = s.desired;
  bad(0, 2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(computeOfps(bad, 1, s.neighbors, stamps, rule, {}).status,
            OfpsStatus::kNonFiniteDesired);
  EXPECT_EQ(computeOfps(Eigen::Matrix3Xd(3, 0), 0, s.neighbors, stamps, rule, {}).status,
            OfpsStatus::kEmptyFormation);
  EXPECT_EQ(computeOfps(s.desired, 6, s.neighbors, stamps, rule, {}).status,
            OfpsStatus::kBadSelfSlot);
  EXPECT_EQ(computeOfps(s.desired, -1, s.neighbors, stamps, rule, {}).status,
            OfpsStatus::kBadSelfSlot);
  std::vector<double> nan_stamps = stamps;
  nan_stamps[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(computeOfps(s.desired, 1, s.neighbors, nan_stamps, rule, {}).status,
            OfpsStatus::kNonFiniteStamp);
  OfpsParams params;
  params.min_agents = 2;
  EXPECT_EQ(computeOfps(s.desired, 1, s.neighbors, stamps, rule, params).status,
            OfpsStatus::kInvalidParameters);
  params = OfpsParams{};
  params.ransac.confidence = 0.0;
  const OfpsResult r = computeOfps(s.desired, 1, s.neighbors, stamps, rule, params);
  EXPECT_EQ(r.status, OfpsStatus::kInvalidParameters);
  EXPECT_TRUE(r.stamps.empty());
  EXPECT_EQ(computeOfps(s.desired, 1, s.neighbors, {}, rule, {}).status, OfpsStatus::kOk);
}

TEST(OfpsTest, PredictionStepListsUsableNeighboursPerStamp) {
  Swarm s(8, 0, 12);
  s.replace(5, hovering(Eigen::Vector3d::Zero(), kT0 - 3.5));  // not fresh at the planning time
  // Slot 4: fine on its first piece, NaN on its second: predicted at kT0 only.
  Coefficients c = Coefficients::Zero(12, 3);
  c.row(0) = motion(kT0).apply(Eigen::Vector3d(s.desired.col(4))).transpose();
  c(6, 1) = std::numeric_limits<double>::quiet_NaN();
  s.replace(4, Trajectory(kT0, Eigen::VectorXd::Constant(2, 0.4), c));
  PredictedNeighbors out;
  const std::vector<double> stamps = {kT0, kT0 + 0.5};
  const PredictionRule rule;
  NeighborFilter filter{8, 0, false, kT0, &rule};
  predictNeighbors(s.neighbors, stamps, filter, out);
  EXPECT_EQ(out.screening.stale, 1);
  EXPECT_EQ(out.usable_agents, 6);
  ASSERT_EQ(out.stamps.size(), 2u);
  EXPECT_EQ(out.stamps[0].slots.size(), 6u);
  EXPECT_EQ(out.stamps[1].slots.size(), 5u);
  EXPECT_EQ(out.stamps[1].positions.cols(), 5);
  for (std::size_t m = 0; m < stamps.size(); ++m) {
    for (std::size_t k = 0; k < out.stamps[m].slots.size(); ++k) {
      const int slot = out.stamps[m].slots[k];
      EXPECT_NE(slot, 5);
      const double t = slot == 4 ? kT0 : stamps[m];  // slot 4 hovers where it should be at kT0
      const Eigen::Vector3d expected = motion(t).apply(Eigen::Vector3d(s.desired.col(slot)));
      EXPECT_LT((out.stamps[m].positions.col(k) - expected).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace flip::planning
