// Central finite-difference gradient checker shared by every cost-term test.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "flip_test/seeded_random.hpp"

namespace flip_test {

struct GradientCheck {
  double max_abs_error = 0.0;  // max_i |analytic_i - numeric_i|
  double max_rel_error = 0.0;  // max_i |analytic_i - numeric_i| / max(scale, |numeric_i|)
  int worst_index = -1;
  Eigen::VectorXd analytic;
  Eigen::VectorXd numeric;
  std::string describe() const {
    std::ostringstream os;
    os << "max_abs=" << max_abs_error << " max_rel=" << max_rel_error << " worst=" << worst_index;
    if (worst_index >= 0) {
      os << " analytic=" << analytic[worst_index] << " numeric=" << numeric[worst_index];
    }
    return os.str();
  }
};

// f(x, grad) returns the cost and writes the analytic gradient (grad is pre-sized). The numeric
// gradient uses a central difference with step h per coordinate; `scale` guards tiny entries.
inline GradientCheck checkGradient(
    const std::function<double(const Eigen::VectorXd&, Eigen::VectorXd&)>& f,
    const Eigen::VectorXd& x, double h = 1e-6, double scale = 1.0) {
  GradientCheck r;
  r.analytic = Eigen::VectorXd::Zero(x.size());
  f(x, r.analytic);
  r.numeric = Eigen::VectorXd::Zero(x.size());
  Eigen::VectorXd xp = x, scratch = Eigen::VectorXd::Zero(x.size());
  for (int i = 0; i < x.size(); ++i) {
    xp[i] = x[i] + h;
    const double fp = f(xp, scratch);
    xp[i] = x[i] - h;
    const double fm = f(xp, scratch);
    xp[i] = x[i];
    r.numeric[i] = (fp - fm) / (2.0 * h);
    const double abs_err = std::abs(r.analytic[i] - r.numeric[i]);
    const double rel_err = abs_err / std::max(scale, std::abs(r.numeric[i]));
    if (rel_err > r.max_rel_error) {
      r.max_rel_error = rel_err;
      r.worst_index = i;
    }
    r.max_abs_error = std::max(r.max_abs_error, abs_err);
  }
  return r;
}

}  // namespace flip_test
