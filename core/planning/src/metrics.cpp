// Formation metrics: Sim(3)-aligned e_dist (FLIP Eq. 1, actual -> desired, mean unsquared residual)
// and the normalized-Laplacian distance (complete or masked graph) with its exact gradient
// (docs/metrics.md).
#include "flip/planning/metrics.hpp"

#include <cmath>
#include <numeric>

namespace flip::planning {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A degree D_i = sum_j ||p_i - p_j||^2 at or below this (m^2) means every agent sits on p_i.
constexpr double kMinDegree = 1e-12;

FormationError failed(FormationErrorStatus status, int agents) {
  FormationError e;
  e.status = status;
  e.agents = agents;
  return e;
}

// Gathers the selected columns (already validated) and evaluates e_dist on them.
FormationError alignedError(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                            const std::vector<int>& agents) {
  const int n = static_cast<int>(agents.size());
  if (n < 3) return failed(FormationErrorStatus::kTooFewAgents, n);
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int k = 0; k < n; ++k) {
    src.col(k) = actual.col(agents[static_cast<std::size_t>(k)]);
    dst.col(k) = desired.col(agents[static_cast<std::size_t>(k)]);
  }
  if (!src.allFinite() || !dst.allFinite()) return failed(FormationErrorStatus::kNonFinite, n);
  // Direction actual -> desired: residuals live in desired units, so shrinking the swarm cannot
  // shrink them (a collapsed swarm scores the desired formation's mean radius).
  const UmeyamaResult fit = umeyama(src, dst, true);
  FormationError e;
  e.agents = n;
  if (fit.status == Sim3Status::kOk) {
    e.status = FormationErrorStatus::kOk;
  } else if (fit.status == Sim3Status::kDegenerate) {
    e.status = FormationErrorStatus::kDegenerate;
  } else {
    return failed(FormationErrorStatus::kNonFinite, n);
  }
  e.alignment = fit.transform;
  const Eigen::VectorXd residual = (dst - e.alignment.apply(src)).colwise().norm().transpose();
  e.value = residual.mean();
  e.max_residual = residual.maxCoeff();
  return e;
}

// L = I - D^-1/2 A D^-1/2 from the points, A masked when `mask` is non-empty; also returns A and
// D^-1/2. False if a degree is ~0.
bool fillLaplacian(const Eigen::Matrix3Xd& p, const EdgeMask& mask, Eigen::MatrixXd& weights,
                   Eigen::VectorXd& inv_sqrt_degree, Eigen::MatrixXd& laplacian) {
  const Eigen::Index n = p.cols();
  const bool masked = mask.size() > 0;
  weights.resize(n, n);
  inv_sqrt_degree.resize(n);
  laplacian.resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    weights(j, j) = 0.0;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double a = masked && mask(i, j) == 0.0 ? 0.0 : (p.col(i) - p.col(j)).squaredNorm();
      weights(i, j) = a;
      weights(j, i) = a;
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double degree = weights.col(i).sum();
    if (!(degree > kMinDegree)) return false;
    inv_sqrt_degree[i] = 1.0 / std::sqrt(degree);
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      laplacian(i, j) =
          (i == j ? 1.0 : 0.0) - weights(i, j) * inv_sqrt_degree[i] * inv_sqrt_degree[j];
    }
  }
  return true;
}

LaplacianStatus checkPoints(const Eigen::Matrix3Xd& points) {
  if (points.cols() < 2) return LaplacianStatus::kTooFewAgents;
  if (!points.allFinite()) return LaplacianStatus::kNonFinite;
  return LaplacianStatus::kOk;
}

bool validMask(const EdgeMask& mask, Eigen::Index n) {
  if (mask.rows() != n || mask.cols() != n) return false;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (mask(j, j) != 0.0) return false;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      if ((mask(i, j) != 0.0 && mask(i, j) != 1.0) || mask(i, j) != mask(j, i)) return false;
    }
  }
  return true;
}

}  // namespace

const char* toString(FormationErrorStatus status) {
  switch (status) {
    case FormationErrorStatus::kOk:
      return "ok";
    case FormationErrorStatus::kDegenerate:
      return "degenerate (coincident or collinear agents)";
    case FormationErrorStatus::kTooFewAgents:
      return "fewer than 3 agents selected";
    case FormationErrorStatus::kSizeMismatch:
      return "actual, desired and selection sizes differ";
    case FormationErrorStatus::kBadSelection:
      return "agent index out of range or repeated";
    case FormationErrorStatus::kNonFinite:
      return "non-finite position";
  }
  return "unknown";
}

bool hasValue(FormationErrorStatus status) {
  return status == FormationErrorStatus::kOk || status == FormationErrorStatus::kDegenerate;
}

FormationError formationError(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired) {
  std::vector<int> all(static_cast<std::size_t>(actual.cols()));
  std::iota(all.begin(), all.end(), 0);
  return formationErrorSubset(actual, desired, all);
}

FormationError formationErrorSubset(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                                    const std::vector<int>& agents) {
  const int n = static_cast<int>(agents.size());
  if (actual.cols() != desired.cols()) return failed(FormationErrorStatus::kSizeMismatch, n);
  std::vector<bool> seen(static_cast<std::size_t>(actual.cols()), false);
  for (const int i : agents) {
    if (i < 0 || i >= actual.cols() || seen[static_cast<std::size_t>(i)]) {
      return failed(FormationErrorStatus::kBadSelection, n);
    }
    seen[static_cast<std::size_t>(i)] = true;
  }
  return alignedError(actual, desired, agents);
}

FormationError formationErrorMasked(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                                    const std::vector<bool>& include) {
  if (actual.cols() != desired.cols() ||
      static_cast<Eigen::Index>(include.size()) != actual.cols()) {
    return failed(FormationErrorStatus::kSizeMismatch, 0);
  }
  std::vector<int> agents;
  for (std::size_t i = 0; i < include.size(); ++i) {
    if (include[i]) agents.push_back(static_cast<int>(i));
  }
  return alignedError(actual, desired, agents);
}

void FormationErrorAverage::add(const FormationError& instant) {
  if (hasValue(instant.status) && std::isfinite(instant.value)) {
    sum_ += instant.value;
    ++samples_;
  } else {
    ++skipped_;
  }
}

double FormationErrorAverage::mean() const { return samples_ > 0 ? sum_ / samples_ : kNaN; }

const char* toString(LaplacianStatus status) {
  switch (status) {
    case LaplacianStatus::kOk:
      return "ok";
    case LaplacianStatus::kTooFewAgents:
      return "fewer than 2 agents";
    case LaplacianStatus::kSizeMismatch:
      return "positions and desired sizes differ";
    case LaplacianStatus::kNonFinite:
      return "non-finite position";
    case LaplacianStatus::kDegenerate:
      return "degenerate (all agents coincide)";
    case LaplacianStatus::kBadAgent:
      return "agent index out of range";
    case LaplacianStatus::kNoDesired:
      return "no desired formation set";
    case LaplacianStatus::kBadMask:
      return "edge mask not N x N symmetric 0/1 with a zero diagonal";
  }
  return "unknown";
}

LaplacianStatus normalizedLaplacian(const Eigen::Matrix3Xd& points, Eigen::MatrixXd& laplacian) {
  const LaplacianStatus status = checkPoints(points);
  if (status != LaplacianStatus::kOk) return status;
  Eigen::MatrixXd weights;
  Eigen::VectorXd inv_sqrt_degree;
  return fillLaplacian(points, EdgeMask(), weights, inv_sqrt_degree, laplacian)
             ? LaplacianStatus::kOk
             : LaplacianStatus::kDegenerate;
}

LaplacianStatus LaplacianDistance::setDesired(const Eigen::Matrix3Xd& desired) {
  mask_.resize(0, 0);
  return store(desired);
}

LaplacianStatus LaplacianDistance::setDesired(const Eigen::Matrix3Xd& desired,
                                              const EdgeMask& mask) {
  mask_.resize(0, 0);
  desired_laplacian_.resize(0, 0);
  if (!validMask(mask, desired.cols())) return LaplacianStatus::kBadMask;
  mask_ = mask;
  return store(desired);
}

LaplacianStatus LaplacianDistance::store(const Eigen::Matrix3Xd& desired) {
  desired_laplacian_.resize(0, 0);
  const LaplacianStatus status = checkPoints(desired);
  if (status != LaplacianStatus::kOk) return status;
  Eigen::MatrixXd laplacian;
  if (!fillLaplacian(desired, mask_, weights_, inv_sqrt_degree_, laplacian)) {
    return LaplacianStatus::kDegenerate;
  }
  desired_laplacian_ = std::move(laplacian);
  delta_.resize(desired.cols(), desired.cols());
  r_.resize(desired.cols());
  return LaplacianStatus::kOk;
}

LaplacianStatus LaplacianDistance::prepare(const Eigen::Matrix3Xd& positions) {
  if (agents() == 0) return LaplacianStatus::kNoDesired;
  if (positions.cols() != agents()) return LaplacianStatus::kSizeMismatch;
  const LaplacianStatus status = checkPoints(positions);
  if (status != LaplacianStatus::kOk) return status;
  if (!fillLaplacian(positions, mask_, weights_, inv_sqrt_degree_, delta_)) {
    return LaplacianStatus::kDegenerate;
  }
  delta_ -= desired_laplacian_;
  return LaplacianStatus::kOk;
}

// df/dD_i = r_i = 2 D_i^-3/2 sum_m A_im dL_im D_m^-1/2 (the degree path of the chain rule).
void LaplacianDistance::computeEdgeTerms() {
  const Eigen::Index n = weights_.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double sum = 0.0;
    for (Eigen::Index m = 0; m < n; ++m) sum += weights_(m, i) * delta_(m, i) * inv_sqrt_degree_[m];
    const double s = inv_sqrt_degree_[i];
    r_[i] = 2.0 * s * s * s * sum;
  }
}

// df/dA_ik for the edge i-k (A_ik = A_ki one variable): direct term plus both degree terms; 0 off
// the mask, where A_ik does not depend on the positions.
double LaplacianDistance::edgeGrad(int i, int k) const {
  return edgeFactor(i, k) *
         (r_[i] + r_[k] - 4.0 * delta_(i, k) * inv_sqrt_degree_[i] * inv_sqrt_degree_[k]);
}

LaplacianResult LaplacianDistance::evaluate(const Eigen::Matrix3Xd& positions,
                                            Eigen::Matrix3Xd* grad) {
  LaplacianResult result;
  result.status = prepare(positions);
  if (result.status != LaplacianStatus::kOk) return result;
  result.value = delta_.squaredNorm();
  if (grad == nullptr) return result;
  computeEdgeTerms();
  const int n = agents();
  grad->setZero(3, n);
  for (int k = 0; k < n; ++k) {
    for (int i = k + 1; i < n; ++i) {
      // dA_ik/dp_k = 2 (p_k - p_i) = -dA_ik/dp_i.
      const Eigen::Vector3d g = 2.0 * edgeGrad(i, k) * (positions.col(k) - positions.col(i));
      grad->col(k) += g;
      grad->col(i) -= g;
    }
  }
  return result;
}

LaplacianResult LaplacianDistance::evaluateAgent(const Eigen::Matrix3Xd& positions, int agent,
                                                 Eigen::Vector3d* grad) {
  LaplacianResult result;
  if (agents() > 0 && (agent < 0 || agent >= agents())) {
    result.status = LaplacianStatus::kBadAgent;
    return result;
  }
  result.status = prepare(positions);
  if (result.status != LaplacianStatus::kOk) return result;
  result.value = delta_.squaredNorm();
  if (grad == nullptr) return result;
  computeEdgeTerms();
  grad->setZero();
  for (int i = 0; i < agents(); ++i) {
    if (i != agent) *grad += 2.0 * edgeGrad(i, agent) * (positions.col(agent) - positions.col(i));
  }
  return result;
}

LaplacianResult laplacianDistance(const Eigen::Matrix3Xd& positions,
                                  const Eigen::Matrix3Xd& desired, Eigen::Matrix3Xd* grad) {
  LaplacianDistance distance;
  LaplacianResult result;
  result.status = distance.setDesired(desired);
  if (result.status != LaplacianStatus::kOk) return result;
  return distance.evaluate(positions, grad);
}

LaplacianResult laplacianDistance(const Eigen::Matrix3Xd& positions,
                                  const Eigen::Matrix3Xd& desired, const EdgeMask& mask,
                                  Eigen::Matrix3Xd* grad) {
  LaplacianDistance distance;
  LaplacianResult result;
  result.status = distance.setDesired(desired, mask);
  if (result.status != LaplacianStatus::kOk) return result;
  return distance.evaluate(positions, grad);
}

}  // namespace flip::planning
