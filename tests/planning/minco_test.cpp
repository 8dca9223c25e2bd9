// MincoS3 tests: boundary, waypoint and continuity conditions, energy against quadrature,
// minimum-jerk optimality against a dense KKT solve, finite-difference checks of every gradient,
// no allocation after reset().
#include "flip/planning/minco.hpp"

#include "flip_test/gradient_check.hpp"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <atomic>
#include <cmath>
#include <cstdlib>

// Counts heap allocations (Eigen and operator new both end in malloc) while g_counting is set.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void noteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

// glibc's own allocator entry points, so the counting hooks below can forward to them.
extern "C" {
void* __libc_malloc(std::size_t size);                     // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t count, std::size_t size);  // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void* ptr, std::size_t size);         // NOLINT(bugprone-reserved-identifier)
void* malloc(std::size_t size) noexcept {
  noteAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  noteAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  noteAllocation();
  return __libc_realloc(ptr, size);
}
}

namespace flip::planning {
namespace {

struct Problem {
  Eigen::Matrix3d head, tail;
  Eigen::Matrix3Xd q;
  Eigen::VectorXd T;
};

Problem randomProblem(unsigned long long seed, int pieces) {
  auto rng = flip_test::seededRng(seed);
  Problem p;
  p.head.col(0) = flip_test::randomVector(rng, 3, -2.0, 2.0);
  p.head.col(1) = flip_test::randomVector(rng, 3, -1.0, 1.0);
  p.head.col(2) = flip_test::randomVector(rng, 3, -1.0, 1.0);
  p.tail.col(0) = flip_test::randomVector(rng, 3, 5.0, 9.0);
  p.tail.col(1) = flip_test::randomVector(rng, 3, -1.0, 1.0);
  p.tail.col(2) = flip_test::randomVector(rng, 3, -1.0, 1.0);
  p.q.resize(3, pieces - 1);
  for (int i = 0; i < pieces - 1; ++i) {
    const double s = (i + 1.0) / pieces;
    p.q.col(i) =
        (1.0 - s) * p.head.col(0) + s * p.tail.col(0) + flip_test::randomVector(rng, 3, -1.5, 1.5);
  }
  p.T = flip_test::randomVector(rng, pieces, 0.5, 2.0);
  return p;
}

MincoS3 solved(const Problem& p) {
  MincoS3 minco;
  minco.reset(p.head, p.tail, static_cast<int>(p.T.size()));
  minco.generate(p.q, p.T);
  return minco;
}

// Composite 3-point Gauss-Legendre quadrature of ||p'''||^2 over every piece, independent of
// MincoS3::energy; exact up to rounding for this quartic integrand.
double quadratureEnergy(const Coefficients& c, const Eigen::VectorXd& T, int intervals = 16) {
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double total = 0.0;
  for (int i = 0; i < T.size(); ++i) {
    const Eigen::Matrix<double, 6, 3> piece = c.middleRows<6>(6 * i);
    const double h = T[i] / intervals;
    for (int k = 0; k < intervals; ++k) {
      for (int g = 0; g < 3; ++g) {
        const double t = (k + 0.5 * (1.0 + nodes[g])) * h;
        total += 0.5 * h * weights[g] * (basisRow(t, 3) * piece).squaredNorm();
      }
    }
  }
  return total;
}

class MincoPieces : public ::testing::TestWithParam<int> {};

TEST_P(MincoPieces, MeetsHeadAndTailBoundaryConditions) {
  const Problem p = randomProblem(11 + GetParam(), GetParam());
  const Trajectory traj = solved(p).trajectory(0.0);
  EXPECT_LT((traj.stateAt(0.0) - p.head).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((traj.stateAt(traj.duration()) - p.tail).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_P(MincoPieces, PassesThroughEveryWaypoint) {
  const Problem p = randomProblem(21 + GetParam(), GetParam());
  const Trajectory traj = solved(p).trajectory(0.0);
  for (int i = 0; i < p.q.cols(); ++i) {
    EXPECT_LT((traj.derivativeInPiece(i, p.T[i], 0) - p.q.col(i)).norm(), 1e-9) << "waypoint " << i;
  }
}

TEST_P(MincoPieces, IsContinuousUpToSnapAtEveryJunction) {
  const Problem p = randomProblem(31 + GetParam(), GetParam());
  const Trajectory traj = solved(p).trajectory(0.0);
  for (int i = 0; i + 1 < traj.pieceCount(); ++i) {
    for (int order = 0; order <= 4; ++order) {
      const Eigen::Vector3d left = traj.derivativeInPiece(i, p.T[i], order);
      const Eigen::Vector3d right = traj.derivativeInPiece(i + 1, 0.0, order);
      EXPECT_LT((left - right).norm(), 1e-8 * std::max(1.0, left.norm()))
          << "junction " << i << " order " << order;
    }
  }
}

TEST_P(MincoPieces, EnergyEqualsQuadratureOfSquaredJerk) {
  const Problem p = randomProblem(41 + GetParam(), GetParam());
  const MincoS3 minco = solved(p);
  const double reference = quadratureEnergy(minco.coeffs(), p.T);
  EXPECT_GT(reference, 0.0);
  EXPECT_NEAR(minco.energy(), reference, 1e-11 * reference);
}

TEST_P(MincoPieces, EnergyPartialGradientsMatchFiniteDifferences) {
  const int m = GetParam();
  const Problem p = randomProblem(51 + m, m);
  const MincoS3 minco = solved(p);
  const int nc = 18 * m;
  Eigen::VectorXd x(nc + m);
  x.head(nc) = Eigen::Map<const Eigen::VectorXd>(minco.coeffs().data(), nc);
  x.tail(m) = p.T;
  const double weight = 0.7;
  auto cost = [&](const Eigen::VectorXd& v, Eigen::VectorXd& grad) {
    const Coefficients c = Eigen::Map<const Coefficients>(v.data(), 6 * m, 3);
    const Eigen::VectorXd T = v.tail(m);
    if (v == x) {  // analytic partials exist at MINCO's own (C, T); probes use quadrature only
      Coefficients grad_c = Coefficients::Zero(6 * m, 3);
      Eigen::VectorXd grad_t = Eigen::VectorXd::Zero(m);
      minco.addEnergyGrad(weight, grad_c, grad_t);
      grad.head(nc) = Eigen::Map<const Eigen::VectorXd>(grad_c.data(), nc);
      grad.tail(m) = grad_t;
    }
    return weight * quadratureEnergy(c, T);
  };
  // J is quadratic in C and quintic in T; this step balances rounding and truncation error.
  const auto check = flip_test::checkGradient(cost, x, 1e-5);
  EXPECT_LT(check.max_rel_error, 1e-6) << check.describe();
  EXPECT_GT(check.analytic.norm(), 1.0);
}

// Test cost K(C(q, T), T) = w_e J + sum_i sum_j w_j ||p_i(t_j) - target||^2 + rho sum T
//   + kappa sum T^2, with t_j = (j / K) T_i. Returns K and writes its partials dK/dC and dK/dT
// at fixed C.
double testCost(const MincoS3& minco, Coefficients& grad_c, Eigen::VectorXd& grad_t) {
  constexpr int kSamples = 7;
  constexpr double kEnergyWeight = 0.05, kRho = 1.3, kKappa = 0.4;
  const Eigen::Vector3d target(1.0, -2.0, 3.0);
  const int m = minco.pieces();
  grad_c.setZero(6 * m, 3);
  grad_t.setZero(m);
  double cost = kEnergyWeight * minco.energy();
  minco.addEnergyGrad(kEnergyWeight, grad_c, grad_t);
  const Coefficients& c = minco.coeffs();
  for (int i = 0; i < m; ++i) {
    const double Ti = minco.durations()[i];
    const Eigen::Matrix<double, 6, 3> piece = c.middleRows<6>(6 * i);
    for (int j = 0; j <= kSamples; ++j) {
      const double s = static_cast<double>(j) / kSamples;
      const double w = 1.0 + 0.5 * std::sin(3.0 * j + i);
      const Eigen::Matrix<double, 1, 6> beta = basisRow(s * Ti, 0);
      const Eigen::RowVector3d err = beta * piece - target.transpose();
      const Eigen::RowVector3d vel = basisRow(s * Ti, 1) * piece;
      cost += w * err.squaredNorm();
      grad_c.middleRows<6>(6 * i) += 2.0 * w * beta.transpose() * err;
      grad_t[i] += 2.0 * w * err.dot(vel) * s;
    }
    cost += kRho * Ti + kKappa * Ti * Ti;
    grad_t[i] += kRho + 2.0 * kKappa * Ti;
  }
  return cost;
}

TEST_P(MincoPieces, PropagatedGradientsMatchFiniteDifferences) {
  const int m = GetParam();
  const Problem p = randomProblem(61 + m, m);
  const int nq = 3 * (m - 1);
  Eigen::VectorXd x(nq + m + 3);
  x.head(nq) = Eigen::Map<const Eigen::VectorXd>(p.q.data(), nq);
  x.segment(nq, m) = p.T;
  x.tail(3) = p.tail.col(0);
  MincoS3 minco;
  Coefficients grad_c;
  Eigen::VectorXd grad_t, grad_t_total;
  Eigen::Matrix3Xd grad_q;
  auto cost = [&](const Eigen::VectorXd& v, Eigen::VectorXd& grad) {
    Eigen::Matrix3d tail = p.tail;
    tail.col(0) = v.tail(3);
    minco.reset(p.head, tail, m);
    minco.generate(Eigen::Map<const Eigen::Matrix3Xd>(v.data(), 3, m - 1), v.segment(nq, m));
    const double k = testCost(minco, grad_c, grad_t);
    minco.propagateGrad(grad_c, grad_t, grad_q, grad_t_total);
    grad.head(nq) = Eigen::Map<const Eigen::VectorXd>(grad_q.data(), nq);
    grad.segment(nq, m) = grad_t_total;
    grad.tail(3) = minco.tailPositionGrad();
    return k;
  };
  const auto check = flip_test::checkGradient(cost, x, 1e-6);
  EXPECT_LT(check.max_rel_error, 1e-5) << check.describe();
  EXPECT_GT(check.analytic.norm(), 1.0);
}

// Minimum-jerk reference: minimize sum_i c_i' Q_i c_i per axis subject to the boundary states,
// the waypoints and p, v, a continuity, by a dense KKT solve. Returns the constraint matrix too.
Coefficients denseMinimumJerk(const Problem& p, Eigen::MatrixXd& constraints) {
  const int m = static_cast<int>(p.T.size());
  const int n = 6 * m;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < m; ++i) {
    for (int k = 3; k < 6; ++k) {
      for (int l = 3; l < 6; ++l) {
        const double fk = k * (k - 1) * (k - 2), fl = l * (l - 1) * (l - 2);
        Q(6 * i + k, 6 * i + l) = fk * fl * std::pow(p.T[i], k + l - 5) / (k + l - 5);
      }
    }
  }
  const int rows = 6 + 4 * (m - 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(rows, 3);
  for (int order = 0; order < 3; ++order) {
    A.block<1, 6>(order, 0) = basisRow(0.0, order);
    b.row(order) = p.head.col(order).transpose();
    A.block<1, 6>(3 + order, n - 6) = basisRow(p.T[m - 1], order);
    b.row(3 + order) = p.tail.col(order).transpose();
  }
  for (int i = 0; i + 1 < m; ++i) {
    const int r = 6 + 4 * i;
    A.block<1, 6>(r, 6 * i) = basisRow(p.T[i], 0);
    b.row(r) = p.q.col(i).transpose();
    for (int order = 0; order < 3; ++order) {
      A.block<1, 6>(r + 1 + order, 6 * i) = basisRow(p.T[i], order);
      A.block<1, 6>(r + 1 + order, 6 * i + 6) = -basisRow(0.0, order);
    }
  }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + rows, n + rows);
  kkt.topLeftCorner(n, n) = 2.0 * Q;
  kkt.topRightCorner(n, rows) = A.transpose();
  kkt.bottomLeftCorner(rows, n) = A;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + rows, 3);
  rhs.bottomRows(rows) = b;
  constraints = A;
  return kkt.fullPivLu().solve(rhs).topRows(n);
}

TEST_P(MincoPieces, MatchesDenseMinimumJerkSolution) {
  const Problem p = randomProblem(71 + GetParam(), GetParam());
  const MincoS3 minco = solved(p);
  Eigen::MatrixXd A;
  const Coefficients reference = denseMinimumJerk(p, A);
  const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
  EXPECT_LT((minco.coeffs() - reference).cwiseAbs().maxCoeff(), 1e-7 * scale);
}

TEST_P(MincoPieces, PerturbingWithinConstraintsIncreasesEnergy) {
  const int m = GetParam();
  const Problem p = randomProblem(81 + m, m);
  const MincoS3 minco = solved(p);
  Eigen::MatrixXd A;
  denseMinimumJerk(p, A);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  ASSERT_EQ(A.cols() - lu.rank(), 2 * m - 2);
  if (m == 1) return;  // six conditions fix the single quintic: nothing to perturb
  const Eigen::MatrixXd kernel = lu.kernel();
  auto rng = flip_test::seededRng(91);
  const double base = quadratureEnergy(minco.coeffs(), p.T);
  for (int trial = 0; trial < 5; ++trial) {
    Coefficients delta(6 * m, 3);
    for (int axis = 0; axis < 3; ++axis) {
      const int dims = static_cast<int>(kernel.cols());
      const Eigen::VectorXd z = flip_test::randomVector(rng, dims, -1.0, 1.0);
      delta.col(axis) = kernel * z;
    }
    delta *= 1e-3 / delta.norm();
    EXPECT_LT((A * delta).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(quadratureEnergy(minco.coeffs() + delta, p.T), base);
    EXPECT_GT(quadratureEnergy(minco.coeffs() - delta, p.T), base);
  }
}

TEST_P(MincoPieces, ReusedInstanceMatchesFreshSolve) {
  const int m = GetParam();
  const Problem first = randomProblem(101 + m, m);
  Problem second = randomProblem(102 + m, m);
  second.head = first.head;
  second.tail = first.tail;
  MincoS3 reused = solved(first);
  reused.generate(second.q, second.T);
  const MincoS3 fresh = solved(second);
  EXPECT_EQ((reused.coeffs() - fresh.coeffs()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(reused.energy(), fresh.energy());
}

TEST_P(MincoPieces, GenerateAndPropagateAllocateNothingAfterReset) {
  const int m = GetParam();
  const Problem p = randomProblem(111 + m, m);
  MincoS3 minco = solved(p);
  Coefficients grad_c = Coefficients::Zero(6 * m, 3);
  Eigen::VectorXd grad_t = Eigen::VectorXd::Zero(m), grad_t_total = Eigen::VectorXd::Zero(m);
  Eigen::Matrix3Xd grad_q = Eigen::Matrix3Xd::Zero(3, m - 1);
  Eigen::VectorXd T2 = p.T * 1.1;

  g_allocations = 0;
  g_counting = true;
  minco.generate(p.q, T2);
  grad_c.setZero();
  grad_t.setZero();
  minco.addEnergyGrad(1.0, grad_c, grad_t);
  minco.propagateGrad(grad_c, grad_t, grad_q, grad_t_total);
  const double e = minco.energy();
  const Eigen::Vector3d tail_grad = minco.tailPositionGrad();
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(e) && tail_grad.allFinite());

  // The counter itself sees Eigen allocations, so the check above can fail.
  g_allocations = 0;
  g_counting = true;
  Eigen::VectorXd sink = Eigen::VectorXd::Zero(64 + m);
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
  EXPECT_EQ(sink.size(), 64 + m);
}

INSTANTIATE_TEST_SUITE_P(PieceCounts, MincoPieces, ::testing::Values(1, 2, 5, 8));

TEST(MincoTimeMapTest, RoundTripsBetweenTauAndTime) {
  for (double tau = -6.0; tau <= 6.0; tau += 0.37) {
    const double T = timeFromTau(tau);
    EXPECT_GT(T, 0.0);
    EXPECT_NEAR(tauFromTime(T), tau, 1e-9 * std::max(1.0, std::abs(tau)));
  }
  for (double T : {0.01, 0.3, 1.0, 1.7, 25.0}) {
    EXPECT_NEAR(timeFromTau(tauFromTime(T)), T, 1e-12 * T);
  }
  EXPECT_DOUBLE_EQ(timeFromTau(0.0), 1.0);
}

TEST(MincoTimeMapTest, TimeGradientMatchesFiniteDifferences) {
  for (double tau : {-4.0, -1.1, -1e-3, 0.0, 1e-3, 0.8, 3.5}) {
    const double h = 1e-6;
    const double numeric = (timeFromTau(tau + h) - timeFromTau(tau - h)) / (2.0 * h);
    EXPECT_NEAR(timeGradTau(tau), numeric, 1e-7) << "tau " << tau;
  }
}

TEST(MincoTimeMapTest, InverseRejectsNonPositiveTimes) {
  EXPECT_TRUE(std::isnan(tauFromTime(0.0)));
  EXPECT_TRUE(std::isnan(tauFromTime(-1.0)));
  EXPECT_TRUE(std::isnan(tauFromTime(std::nan(""))));
}

}  // namespace
}  // namespace flip::planning
