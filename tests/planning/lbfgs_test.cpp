// lbfgsMinimize tests: Rosenbrock in 2-D and 100-D, every status reached on purpose, and the
// returned point never worse than the start.
#include "flip/planning/lbfgs.hpp"

#include "flip_test/gradient_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

namespace flip::planning {
namespace {

// Extended Rosenbrock: sum over consecutive pairs of 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2.
double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  double f = 0.0;
  g.setZero();
  for (int i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i];
    const double b = 1.0 - x[i];
    f += 100.0 * a * a + b * b;
    g[i] += -400.0 * a * x[i] - 2.0 * b;
    g[i + 1] += 200.0 * a;
  }
  return f;
}

double quadratic(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  g = 2.0 * x;
  return x.squaredNorm();
}

// Evaluates f at x and checks the result is consistent with it and no worse than f_start.
void expectNoWorseThanStart(const LbfgsCost& f, const Eigen::VectorXd& x, const LbfgsResult& r,
                            double f_start) {
  Eigen::VectorXd g(x.size());
  const double fx = f(x, g);
  EXPECT_DOUBLE_EQ(r.cost, fx) << toString(r.status);
  EXPECT_LE(fx, f_start) << toString(r.status);
}

Eigen::VectorXd rosenbrockStart(int n) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = i % 2 == 0 ? -1.2 : 1.0;
  return x;
}

double costAt(const LbfgsCost& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(x.size());
  return f(x, g);
}

TEST(LbfgsTest, RosenbrockGradientMatchesFiniteDifferences) {
  auto rng = flip_test::seededRng(3);
  const Eigen::VectorXd x = flip_test::randomVector(rng, 6, -1.5, 1.5);
  const auto check = flip_test::checkGradient(rosenbrock, x);
  EXPECT_LT(check.max_rel_error, 1e-7) << check.describe();
}

TEST(LbfgsTest, ConvergesOnTwoDimensionalRosenbrock) {
  Eigen::VectorXd x = rosenbrockStart(2);
  LbfgsParams params;
  params.g_epsilon = 1e-8;
  params.past = 0;
  const LbfgsResult r = lbfgsMinimize(x, rosenbrock, params);
  EXPECT_EQ(r.status, LbfgsStatus::kConverged) << toString(r.status);
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 1.0, 1e-6);
  EXPECT_LT(r.cost, 1e-12);
  EXPECT_GT(r.iterations, 10);
  EXPECT_GE(r.evaluations, r.iterations);
}

TEST(LbfgsTest, ConvergesOnHundredDimensionalRosenbrockWithDefaults) {
  Eigen::VectorXd x = rosenbrockStart(100);
  const LbfgsResult r = lbfgsMinimize(x, rosenbrock, LbfgsParams{});
  EXPECT_TRUE(r.status == LbfgsStatus::kConverged || r.status == LbfgsStatus::kStalled)
      << toString(r.status);
  EXPECT_LT((x - Eigen::VectorXd::Ones(100)).lpNorm<Eigen::Infinity>(), 1e-3);
  EXPECT_LT(r.cost, 1e-6);
}

TEST(LbfgsTest, StopsWithZeroIterationsAtAStationaryStart) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  const LbfgsResult r = lbfgsMinimize(x, quadratic, LbfgsParams{});
  EXPECT_EQ(r.status, LbfgsStatus::kConverged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.evaluations, 1);
}

TEST(LbfgsTest, RejectsInvalidParametersAndLeavesXUntouched) {
  std::vector<LbfgsParams> bad(12);
  bad[0].memory = 0;
  bad[1].g_epsilon = -1.0;
  bad[2].past = -1;
  bad[3].delta = std::numeric_limits<double>::quiet_NaN();
  bad[4].max_iterations = -5;
  bad[5].max_linesearch = 0;
  bad[6].min_step = 0.0;
  bad[7].max_step = 1e-30;
  bad[8].f_dec_coeff = 0.6;
  bad[9].s_curv_coeff = 5e-5;  // below f_dec_coeff
  bad[10].cautious_factor = -1.0;
  bad[11].machine_prec = 0.0;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Eigen::VectorXd x = rosenbrockStart(2);
    const LbfgsResult r = lbfgsMinimize(x, rosenbrock, bad[i]);
    EXPECT_EQ(r.status, LbfgsStatus::kInvalidParameters) << "case " << i;
    EXPECT_EQ(r.evaluations, 0) << "case " << i;
    EXPECT_EQ(x, rosenbrockStart(2)) << "case " << i;
  }
  Eigen::VectorXd empty;
  EXPECT_EQ(lbfgsMinimize(empty, rosenbrock, LbfgsParams{}).status,
            LbfgsStatus::kInvalidParameters);
  Eigen::VectorXd x = rosenbrockStart(2);
  EXPECT_EQ(lbfgsMinimize(x, LbfgsCost{}, LbfgsParams{}).status, LbfgsStatus::kInvalidParameters);
}

TEST(LbfgsTest, RejectsNonFiniteStart) {
  Eigen::VectorXd x = rosenbrockStart(2);
  x[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(lbfgsMinimize(x, rosenbrock, LbfgsParams{}).status, LbfgsStatus::kNonFiniteStart);

  auto nan_cost = [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
    g.setOnes();
    return v[0] > 0.0 ? std::nan("") : 1.0;
  };
  Eigen::VectorXd y = Eigen::VectorXd::Ones(2);
  EXPECT_EQ(lbfgsMinimize(y, nan_cost, LbfgsParams{}).status, LbfgsStatus::kNonFiniteStart);

  auto nan_gradient = [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
    g.setConstant(std::nan(""));
    return v.squaredNorm();
  };
  EXPECT_EQ(lbfgsMinimize(y, nan_gradient, LbfgsParams{}).status, LbfgsStatus::kNonFiniteStart);
  EXPECT_EQ(y, Eigen::VectorXd::Ones(2));
}

TEST(LbfgsTest, StopsAtMaxIterations) {
  Eigen::VectorXd x = rosenbrockStart(2);
  LbfgsParams params;
  params.max_iterations = 3;
  const LbfgsResult r = lbfgsMinimize(x, rosenbrock, params);
  EXPECT_EQ(r.status, LbfgsStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 3);
  expectNoWorseThanStart(rosenbrock, x, r, costAt(rosenbrock, rosenbrockStart(2)));
}

TEST(LbfgsTest, StopsWhenTheProgressCallbackCancels) {
  Eigen::VectorXd x = rosenbrockStart(2);
  int calls = 0;
  auto progress = [&calls](const Eigen::VectorXd&, double, int iteration) {
    ++calls;
    return iteration < 2;
  };
  const LbfgsResult r = lbfgsMinimize(x, rosenbrock, LbfgsParams{}, progress);
  EXPECT_EQ(r.status, LbfgsStatus::kCanceled);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(calls, 2);
  expectNoWorseThanStart(rosenbrock, x, r, costAt(rosenbrock, rosenbrockStart(2)));
}

TEST(LbfgsTest, StallsWhenRelativeDecreaseOverPastIsBelowDelta) {
  Eigen::VectorXd x = rosenbrockStart(2);
  LbfgsParams params;
  params.g_epsilon = 0.0;
  params.delta = 1e-3;
  const LbfgsResult r = lbfgsMinimize(x, rosenbrock, params);
  EXPECT_EQ(r.status, LbfgsStatus::kStalled) << toString(r.status);
  EXPECT_GE(r.iterations, params.past);
  expectNoWorseThanStart(rosenbrock, x, r, costAt(rosenbrock, rosenbrockStart(2)));
}

// A sign-flipped gradient makes -g an ascent direction: Armijo fails at every step.
double wrongSignQuadratic(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  g = -2.0 * x;
  return x.squaredNorm();
}

TEST(LbfgsTest, ReportsLineSearchFailureForAWrongGradient) {
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(4, 1.5);
  LbfgsParams params;
  params.max_linesearch = 5;
  Eigen::VectorXd x = start;
  const LbfgsResult r = lbfgsMinimize(x, wrongSignQuadratic, params);
  EXPECT_EQ(r.status, LbfgsStatus::kLineSearchFailed);
  EXPECT_EQ(r.evaluations, 1 + params.max_linesearch);
  EXPECT_EQ(x, start);
  expectNoWorseThanStart(wrongSignQuadratic, x, r, start.squaredNorm());
}

TEST(LbfgsTest, ReportsMinStepWhenBisectionShrinksPastIt) {
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(4, 1.5);
  LbfgsParams params;
  params.min_step = 1e-6;
  Eigen::VectorXd x = start;
  const LbfgsResult r = lbfgsMinimize(x, wrongSignQuadratic, params);
  EXPECT_EQ(r.status, LbfgsStatus::kMinStepReached);
  EXPECT_EQ(x, start);
}

TEST(LbfgsTest, ReportsMaxStepOnAFunctionUnboundedBelow) {
  auto slope = [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
    g.setConstant(-1.0);
    return -v.sum();
  };
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(2);
  LbfgsParams params;
  params.max_step = 1e3;
  Eigen::VectorXd x = start;
  const LbfgsResult r = lbfgsMinimize(x, slope, params);
  EXPECT_EQ(r.status, LbfgsStatus::kMaxStepReached);
  expectNoWorseThanStart(slope, x, r, 0.0);
}

TEST(LbfgsTest, ReportsRoundingLimitWhenTheBracketCollapsesOnAWall) {
  // f falls with slope -1 up to a wall at x = 1 and the gradient never shows the wall: every step
  // short of it fails the curvature test and every step past it fails Armijo.
  auto wall = [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
    g.setConstant(-1.0);
    return v[0] < 1.0 ? -v[0] : 1e6;
  };
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd x = start;
  const LbfgsResult r = lbfgsMinimize(x, wall, LbfgsParams{});
  EXPECT_EQ(r.status, LbfgsStatus::kRoundingLimit);
  EXPECT_EQ(x, start);
  expectNoWorseThanStart(wall, x, r, 0.0);
}

TEST(LbfgsTest, ReportsNotDescentWhenTheDirectionalDerivativeUnderflows) {
  // g = 1e-170 per entry: g'd = -2e-340 rounds to zero, so no descent can be certified.
  auto tiny_slope = [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
    g.setConstant(1e-170);
    return 1e-170 * v.sum();
  };
  LbfgsParams params;
  params.g_epsilon = 0.0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  const LbfgsResult r = lbfgsMinimize(x, tiny_slope, params);
  EXPECT_EQ(r.status, LbfgsStatus::kNotDescent);
  EXPECT_FALSE(isUsable(r.status));
}

TEST(LbfgsTest, TreatsNonFiniteTrialPointsAsTooFar) {
  // log barrier: NaN for x >= 2, so the first trial steps overshoot into NaN and must be bisected.
  auto barrier = [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
    const double s = 2.0 - v[0];
    g[0] = 1.0 / s - 1.0;
    return -std::log(s) - v[0];
  };
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, -40.0);
  const double f_start = costAt(barrier, x);
  LbfgsParams params;
  params.g_epsilon = 1e-9;
  const LbfgsResult r = lbfgsMinimize(x, barrier, params);
  EXPECT_TRUE(isUsable(r.status)) << toString(r.status);
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  expectNoWorseThanStart(barrier, x, r, f_start);
}

TEST(LbfgsTest, NamesEveryStatusAndClassifiesUsability) {
  const LbfgsStatus all[] = {
      LbfgsStatus::kConverged,        LbfgsStatus::kStalled,           LbfgsStatus::kCanceled,
      LbfgsStatus::kMaxIterations,    LbfgsStatus::kInvalidParameters, LbfgsStatus::kNonFiniteStart,
      LbfgsStatus::kLineSearchFailed, LbfgsStatus::kMinStepReached,    LbfgsStatus::kMaxStepReached,
      LbfgsStatus::kRoundingLimit,    LbfgsStatus::kNotDescent};
  std::set<std::string> names;
  for (LbfgsStatus s : all) names.insert(toString(s));
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_EQ(names.count("unknown"), 0u);
  EXPECT_TRUE(isUsable(LbfgsStatus::kMaxIterations));
  EXPECT_TRUE(isUsable(LbfgsStatus::kRoundingLimit));
  EXPECT_FALSE(isUsable(LbfgsStatus::kInvalidParameters));
  EXPECT_FALSE(isUsable(LbfgsStatus::kNonFiniteStart));
}

}  // namespace
}  // namespace flip::planning
