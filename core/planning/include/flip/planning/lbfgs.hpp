// Limited-memory BFGS with a weak-Wolfe line search (Lewis & Overton bisection/expansion) and the
// Li-Fukushima cautious update. Nocedal & Wright ch. 7; Lewis & Overton, Math. Prog. 2013.
#pragma once

#include <Eigen/Core>

#include <functional>

namespace flip::planning {

struct LbfgsParams {
  int memory = 8;                 // stored correction pairs; 4..32 is typical
  double g_epsilon = 1e-5;        // stop when ||g||_inf / max(1, ||x||_inf) < g_epsilon
  int past = 3;                   // delta test distance in iterations; 0 disables it
  double delta = 1e-6;            // stop when |f(k-past) - f(k)| / max(1, |f(k)|) < delta
  int max_iterations = 0;         // 0 = unlimited; planners cap this (e.g. 200)
  int max_linesearch = 64;        // evaluations per line search before giving up
  double min_step = 1e-20;        // line search lower bound on the step
  double max_step = 1e20;         // line search upper bound on the step
  double f_dec_coeff = 1e-4;      // Armijo sufficient-decrease constant c1, in (0, 0.5)
  double s_curv_coeff = 0.9;      // weak-Wolfe curvature constant c2, in (c1, 1)
  double cautious_factor = 1e-6;  // skip the update if y's <= eps * ||s||^2 * ||g||
  double machine_prec = 1e-16;    // relative precision used to detect rounding stalls
};

enum class LbfgsStatus {
  kConverged,          // gradient test met
  kStalled,            // delta test met: relative decrease over `past` iterations below delta
  kCanceled,           // the progress callback asked to stop
  kMaxIterations,      // max_iterations reached; x is the best point so far (usable)
  kInvalidParameters,  // a parameter is out of range; x untouched
  kNonFiniteStart,     // cost or gradient at the start point is NaN or infinite
  kLineSearchFailed,   // max_linesearch evaluations without a weak-Wolfe point
  kMinStepReached,     // the step fell below min_step
  kMaxStepReached,     // the step exceeded max_step
  kRoundingLimit,      // relative width of the bracket below machine precision
  kNotDescent,         // the search direction is not a descent direction
};
const char* toString(LbfgsStatus status);
// Statuses after which x holds a point no worse than the start and the result may be used.
// lbfgsMinimize only ever moves x to a point that passed the Armijo test, and restores the last
// such point when a line search ends without one, so f(x) <= f(start) for every status that gets
// past the start point. Hence the line-search outcomes (kLineSearchFailed, kMinStepReached,
// kMaxStepReached, kRoundingLimit) are usable, like kConverged, kStalled, kCanceled and
// kMaxIterations. Not usable: kInvalidParameters, kNonFiniteStart, kNotDescent (rounding or a
// broken gradient made g'd >= 0).
bool isUsable(LbfgsStatus status);

struct LbfgsResult {
  LbfgsStatus status = LbfgsStatus::kInvalidParameters;
  double cost = 0.0;    // f at the returned x
  int iterations = 0;   // completed iterations
  int evaluations = 0;  // cost function calls
};

// Returns f(x) and writes its gradient into grad (already sized like x).
using LbfgsCost = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;
// Called after each iteration; return false to cancel.
using LbfgsProgress = std::function<bool(const Eigen::VectorXd& x, double f, int iteration)>;

// Minimizes f starting from x; x is overwritten with the final point (the best accepted one). The
// last call of f may have been at a rejected trial point: re-evaluate at x if f keeps state.
// A NaN or infinite cost or gradient at a trial point counts as a step that went too far.
LbfgsResult lbfgsMinimize(Eigen::VectorXd& x, const LbfgsCost& f, const LbfgsParams& params,
                          const LbfgsProgress& progress = {});

}  // namespace flip::planning
