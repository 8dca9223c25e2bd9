// L-BFGS two-loop recursion with a Lewis-Overton weak-Wolfe line search (bisection / doubling) and
// the Li-Fukushima cautious update; x always holds the last accepted point, so f never increases.
#include "flip/planning/lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace flip::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool validParams(const LbfgsParams& p) {
  const double reals[] = {p.g_epsilon,   p.delta,        p.min_step,        p.max_step,
                          p.f_dec_coeff, p.s_curv_coeff, p.cautious_factor, p.machine_prec};
  for (double r : reals) {
    if (!std::isfinite(r)) return false;
  }
  return p.memory >= 1 && p.g_epsilon >= 0.0 && p.past >= 0 && p.delta >= 0.0 &&
         p.max_iterations >= 0 && p.max_linesearch >= 1 && p.min_step > 0.0 &&
         p.max_step > p.min_step && p.f_dec_coeff > 0.0 && p.f_dec_coeff < 0.5 &&
         p.s_curv_coeff > p.f_dec_coeff && p.s_curv_coeff < 1.0 && p.cautious_factor >= 0.0 &&
         p.machine_prec > 0.0 && p.machine_prec < 1.0;
}

// Calls the user function; a non-finite value or gradient (or a resized gradient) counts as +inf,
// which the line search treats as a step that went too far.
double evaluate(const LbfgsCost& f, const Eigen::VectorXd& x, Eigen::VectorXd& grad,
                int& evaluations) {
  ++evaluations;
  const double value = f(x, grad);
  if (!std::isfinite(value) || grad.size() != x.size() || !grad.allFinite()) {
    grad.resize(x.size());
    return kInf;
  }
  return value;
}

struct LineSearchPoint {
  LbfgsStatus status = LbfgsStatus::kLineSearchFailed;
  bool accepted = false;
};

// Lewis-Overton weak-Wolfe search along d from (x0, f0, g0). On success x, f, g hold the accepted
// point; otherwise they are left at an unaccepted trial and the caller restores (x0, f0, g0).
LineSearchPoint lineSearch(const LbfgsCost& f, const LbfgsParams& p, const Eigen::VectorXd& x0,
                           double f0, double dg0, const Eigen::VectorXd& d, double step,
                           Eigen::VectorXd& x, double& fx, Eigen::VectorXd& g, int& evaluations) {
  LineSearchPoint out;
  double lo = 0.0, hi = kInf;
  for (int k = 0; k < p.max_linesearch; ++k) {
    x = x0 + step * d;
    fx = evaluate(f, x, g, evaluations);
    if (!(fx <= f0 + p.f_dec_coeff * step * dg0)) {
      hi = step;  // Armijo failed (or non-finite): shrink
    } else if (g.dot(d) < p.s_curv_coeff * dg0) {
      lo = step;  // curvature failed: the minimum lies further
    } else {
      out.accepted = true;
      out.status = LbfgsStatus::kConverged;
      return out;
    }
    step = hi < kInf ? 0.5 * (lo + hi) : 2.0 * step;
    if (step < p.min_step) {
      out.status = LbfgsStatus::kMinStepReached;
      return out;
    }
    if (step > p.max_step) {
      out.status = LbfgsStatus::kMaxStepReached;
      return out;
    }
    // The bracket cannot be split any more: relative width below precision, or the midpoint
    // rounded onto an end point.
    if (hi < kInf && (hi - lo <= p.machine_prec * hi || step <= lo || step >= hi)) {
      out.status = LbfgsStatus::kRoundingLimit;
      return out;
    }
  }
  out.status = LbfgsStatus::kLineSearchFailed;
  return out;
}

// Correction pairs in a ring buffer; computes d = -H g by the two-loop recursion.
class Memory {
 public:
  Memory(int n, int size) : s_(n, size), y_(n, size), rho_(size), alpha_(size) {}

  int count() const { return count_; }

  void push(const Eigen::VectorXd& s, const Eigen::VectorXd& y, double ys) {
    const int size = static_cast<int>(s_.cols());
    newest_ = (newest_ + 1) % size;
    s_.col(newest_) = s;
    y_.col(newest_) = y;
    rho_[newest_] = 1.0 / ys;
    gamma_ = ys / y.squaredNorm();
    count_ = std::min(count_ + 1, size);
  }

  void direction(const Eigen::VectorXd& g, Eigen::VectorXd& d) {
    const int size = static_cast<int>(s_.cols());
    d = -g;
    if (count_ == 0) return;
    int j = newest_;
    for (int k = 0; k < count_; ++k, j = (j + size - 1) % size) {
      alpha_[j] = rho_[j] * s_.col(j).dot(d);
      d -= alpha_[j] * y_.col(j);
    }
    d *= gamma_;
    j = (newest_ + size - count_ + 1) % size;
    for (int k = 0; k < count_; ++k, j = (j + 1) % size) {
      const double beta = rho_[j] * y_.col(j).dot(d);
      d += (alpha_[j] - beta) * s_.col(j);
    }
  }

 private:
  Eigen::MatrixXd s_, y_;
  Eigen::VectorXd rho_, alpha_;
  double gamma_ = 1.0;
  int newest_ = -1;
  int count_ = 0;
};

bool gradientTestMet(const Eigen::VectorXd& x, const Eigen::VectorXd& g, double g_epsilon) {
  return g.lpNorm<Eigen::Infinity>() / std::max(1.0, x.lpNorm<Eigen::Infinity>()) <= g_epsilon;
}

}  // namespace

const char* toString(LbfgsStatus status) {
  switch (status) {
    case LbfgsStatus::kConverged:
      return "converged";
    case LbfgsStatus::kStalled:
      return "stalled";
    case LbfgsStatus::kCanceled:
      return "canceled";
    case LbfgsStatus::kMaxIterations:
      return "maximum iterations reached";
    case LbfgsStatus::kInvalidParameters:
      return "invalid parameters";
    case LbfgsStatus::kNonFiniteStart:
      return "non-finite cost or gradient at the start point";
    case LbfgsStatus::kLineSearchFailed:
      return "line search failed";
    case LbfgsStatus::kMinStepReached:
      return "line search step below min_step";
    case LbfgsStatus::kMaxStepReached:
      return "line search step above max_step";
    case LbfgsStatus::kRoundingLimit:
      return "line search bracket at rounding limit";
    case LbfgsStatus::kNotDescent:
      return "search direction is not a descent direction";
  }
  return "unknown";
}

bool isUsable(LbfgsStatus status) {
  switch (status) {
    case LbfgsStatus::kConverged:
    case LbfgsStatus::kStalled:
    case LbfgsStatus::kCanceled:
    case LbfgsStatus::kMaxIterations:
    case LbfgsStatus::kLineSearchFailed:
    case LbfgsStatus::kMinStepReached:
    case LbfgsStatus::kMaxStepReached:
    case LbfgsStatus::kRoundingLimit:
      return true;
    case LbfgsStatus::kInvalidParameters:
    case LbfgsStatus::kNonFiniteStart:
    case LbfgsStatus::kNotDescent:
      return false;
  }
  return false;
}

LbfgsResult lbfgsMinimize(Eigen::VectorXd& x, const LbfgsCost& f, const LbfgsParams& params,
                          const LbfgsProgress& progress) {
  LbfgsResult result;
  const int n = static_cast<int>(x.size());
  if (n == 0 || !f || !validParams(params)) {
    result.status = LbfgsStatus::kInvalidParameters;
    return result;
  }
  if (!x.allFinite()) {
    result.status = LbfgsStatus::kNonFiniteStart;
    return result;
  }

  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  double fx = evaluate(f, x, g, result.evaluations);
  result.cost = fx;
  if (!std::isfinite(fx)) {
    result.status = LbfgsStatus::kNonFiniteStart;
    return result;
  }
  if (gradientTestMet(x, g, params.g_epsilon)) {
    result.status = LbfgsStatus::kConverged;
    return result;
  }

  Memory memory(n, params.memory);
  Eigen::VectorXd d = -g, x_prev(n), g_prev(n), s(n), y(n);
  std::vector<double> history(static_cast<std::size_t>(std::max(params.past, 1)), fx);

  for (;;) {
    const double dg = g.dot(d);
    if (!(dg < 0.0)) {
      result.status = LbfgsStatus::kNotDescent;
      break;
    }
    // First step 1/||d|| while no curvature pair scales d, then the unit (quasi-Newton) step.
    double step = memory.count() == 0 ? 1.0 / d.norm() : 1.0;
    step = std::clamp(step, params.min_step, params.max_step);

    x_prev = x;
    g_prev = g;
    const double f_prev = fx;
    const LineSearchPoint ls =
        lineSearch(f, params, x_prev, f_prev, dg, d, step, x, fx, g, result.evaluations);
    if (!ls.accepted) {
      x = x_prev;
      g = g_prev;
      fx = f_prev;
      result.status = ls.status;
      break;
    }
    ++result.iterations;

    if (progress && !progress(x, fx, result.iterations)) {
      result.status = LbfgsStatus::kCanceled;
      break;
    }
    if (gradientTestMet(x, g, params.g_epsilon)) {
      result.status = LbfgsStatus::kConverged;
      break;
    }
    if (params.past > 0) {
      const std::size_t slot = static_cast<std::size_t>(result.iterations % params.past);
      if (result.iterations >= params.past &&
          std::abs(history[slot] - fx) / std::max(1.0, std::abs(fx)) < params.delta) {
        result.status = LbfgsStatus::kStalled;
        break;
      }
      history[slot] = fx;
    }
    if (params.max_iterations > 0 && result.iterations >= params.max_iterations) {
      result.status = LbfgsStatus::kMaxIterations;
      break;
    }

    // Cautious update (Li-Fukushima): keep the pair only if y's > eps ||s||^2 ||g||.
    s = x - x_prev;
    y = g - g_prev;
    const double ys = y.dot(s);
    if (ys > params.cautious_factor * s.squaredNorm() * g.norm()) memory.push(s, y, ys);
    memory.direction(g, d);
  }
  result.cost = fx;
  return result;
}

}  // namespace flip::planning
