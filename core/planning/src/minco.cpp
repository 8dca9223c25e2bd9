// MINCO s = 3: banded (6/6) system M(T) C = b(q) solved by LU without pivoting in O(M), jerk energy
// with partial gradients, and the adjoint propagation of (dK/dC, dK/dT) to (dK/dq, dK/dT).
#include "flip/planning/minco.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace flip::planning {
namespace {

constexpr int kBandwidth = 6;

// Row vector of derivative `order` of piece `c` (6 x 3 block, ascending powers) at local time t.
Eigen::RowVector3d pieceDerivative(const Eigen::Ref<const Coefficients>& c, double t, int order) {
  Eigen::RowVector3d value = Eigen::RowVector3d::Zero();
  // Horner on the differentiated polynomial: sum_k k!/(k-order)! c_k t^(k-order).
  for (int k = 5; k >= order; --k) {
    double factor = 1.0;
    for (int j = 0; j < order; ++j) factor *= static_cast<double>(k - j);
    value = value * t + factor * c.row(k);
  }
  return value;
}

}  // namespace

void MincoS3::BandedSystem::reset(int n, int lower, int upper) {
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  data_.assign(static_cast<std::size_t>(n) * (lower + upper + 1), 0.0);
}

void MincoS3::BandedSystem::setZero() { std::fill(data_.begin(), data_.end(), 0.0); }

// Row-major band: element (i, j) with -lower <= j - i <= upper at i * width + (j - i + lower).
double& MincoS3::BandedSystem::operator()(int i, int j) {
  return data_[static_cast<std::size_t>(i) * (lower_ + upper_ + 1) + (j - i + lower_)];
}

void MincoS3::BandedSystem::factorizeLU() {
  const int width = lower_ + upper_ + 1;
  double* a = data_.data();
  auto at = [a, width, this](int i, int j) -> double& { return a[i * width + (j - i + lower_)]; };
  for (int k = 0; k < n_; ++k) {
    const double inv_pivot = 1.0 / at(k, k);
    const int i_end = std::min(k + lower_, n_ - 1);
    const int j_end = std::min(k + upper_, n_ - 1);
    for (int i = k + 1; i <= i_end; ++i) {
      double& l_ik = at(i, k);
      if (l_ik == 0.0) continue;
      l_ik *= inv_pivot;
      for (int j = k + 1; j <= j_end; ++j) at(i, j) -= l_ik * at(k, j);
    }
  }
}

void MincoS3::BandedSystem::solve(Eigen::Ref<Eigen::MatrixXd> b) const {
  const int width = lower_ + upper_ + 1;
  const double* a = data_.data();
  auto at = [a, width, this](int i, int j) { return a[i * width + (j - i + lower_)]; };
  // L y = b, L unit lower triangular.
  for (int i = 0; i < n_; ++i) {
    for (int j = std::max(0, i - lower_); j < i; ++j) {
      const double l_ij = at(i, j);
      if (l_ij != 0.0) b.row(i) -= l_ij * b.row(j);
    }
  }
  // U x = y.
  for (int i = n_ - 1; i >= 0; --i) {
    const int j_end = std::min(i + upper_, n_ - 1);
    for (int j = i + 1; j <= j_end; ++j) {
      const double u_ij = at(i, j);
      if (u_ij != 0.0) b.row(i) -= u_ij * b.row(j);
    }
    b.row(i) /= at(i, i);
  }
}

void MincoS3::BandedSystem::solveAdjoint(Eigen::Ref<Eigen::MatrixXd> b) const {
  const int width = lower_ + upper_ + 1;
  const double* a = data_.data();
  auto at = [a, width, this](int i, int j) { return a[i * width + (j - i + lower_)]; };
  // U^T z = b, U^T lower triangular.
  for (int i = 0; i < n_; ++i) {
    for (int j = std::max(0, i - upper_); j < i; ++j) {
      const double u_ji = at(j, i);
      if (u_ji != 0.0) b.row(i) -= u_ji * b.row(j);
    }
    b.row(i) /= at(i, i);
  }
  // L^T x = z, L^T unit upper triangular.
  for (int i = n_ - 1; i >= 0; --i) {
    const int j_end = std::min(i + lower_, n_ - 1);
    for (int j = i + 1; j <= j_end; ++j) {
      const double l_ji = at(j, i);
      if (l_ji != 0.0) b.row(i) -= l_ji * b.row(j);
    }
  }
}

void MincoS3::reset(const Eigen::Matrix3d& head, const Eigen::Matrix3d& tail, int pieces) {
  assert(pieces >= 1);
  pieces_ = std::max(pieces, 0);
  head_ = head;
  tail_ = tail;
  const int n = 6 * pieces_;
  T_ = Eigen::VectorXd::Ones(pieces_);
  system_.reset(n, kBandwidth, kBandwidth);
  coeffs_ = Coefficients::Zero(n, 3);
  adjoint_ = Eigen::MatrixXd::Zero(n, 3);
}

void MincoS3::generate(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T) {
  const int m = pieces_;
  assert(m >= 1 && q.cols() == m - 1 && T.size() == m);
  if (m < 1 || q.cols() != m - 1 || T.size() != m) return;
  T_ = T;
  system_.setZero();
  coeffs_.setZero();

  // Head rows 0..2: c_{0,0} = p0, c_{0,1} = v0, 2 c_{0,2} = a0.
  system_(0, 0) = 1.0;
  system_(1, 1) = 1.0;
  system_(2, 2) = 2.0;
  coeffs_.topRows<3>() = head_.transpose();

  for (int i = 0; i < m - 1; ++i) {
    const double t1 = T[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * i + 3;  // first row of junction i (between pieces i and i + 1)
    const int c = 6 * i;      // first column of piece i
    // Jerk continuity.
    system_(r, c + 3) = 6.0;
    system_(r, c + 4) = 24.0 * t1;
    system_(r, c + 5) = 60.0 * t2;
    system_(r, c + 9) = -6.0;
    // Snap continuity.
    system_(r + 1, c + 4) = 24.0;
    system_(r + 1, c + 5) = 120.0 * t1;
    system_(r + 1, c + 10) = -24.0;
    // Waypoint p_i(T_i) = q_i and position continuity.
    const double powers[6] = {1.0, t1, t2, t3, t4, t5};
    for (int k = 0; k < 6; ++k) {
      system_(r + 2, c + k) = powers[k];
      system_(r + 3, c + k) = powers[k];
    }
    system_(r + 3, c + 6) = -1.0;
    // Velocity continuity.
    for (int k = 1; k < 6; ++k) system_(r + 4, c + k) = k * powers[k - 1];
    system_(r + 4, c + 7) = -1.0;
    // Acceleration continuity.
    for (int k = 2; k < 6; ++k) system_(r + 5, c + k) = k * (k - 1) * powers[k - 2];
    system_(r + 5, c + 8) = -2.0;
    coeffs_.row(r + 2) = q.col(i).transpose();
  }

  // Tail rows 6M-3..6M-1: p, v, a of the last piece at T_{M-1}.
  {
    const double t1 = T[m - 1], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const double powers[6] = {1.0, t1, t2, t3, t4, t5};
    const int r = 6 * m - 3;
    const int c = 6 * (m - 1);
    for (int k = 0; k < 6; ++k) system_(r, c + k) = powers[k];
    for (int k = 1; k < 6; ++k) system_(r + 1, c + k) = k * powers[k - 1];
    for (int k = 2; k < 6; ++k) system_(r + 2, c + k) = k * (k - 1) * powers[k - 2];
    coeffs_.bottomRows<3>() = tail_.transpose();
  }

  system_.factorizeLU();
  system_.solve(coeffs_);
}

double MincoS3::energy() const {
  double total = 0.0;
  for (int i = 0; i < pieces_; ++i) {
    const double t1 = T_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * i;
    const auto c3 = coeffs_.row(r + 3), c4 = coeffs_.row(r + 4), c5 = coeffs_.row(r + 5);
    total += 36.0 * c3.squaredNorm() * t1 + 144.0 * c3.dot(c4) * t2 +
             (192.0 * c4.squaredNorm() + 240.0 * c3.dot(c5)) * t3 + 720.0 * c4.dot(c5) * t4 +
             720.0 * c5.squaredNorm() * t5;
  }
  return total;
}

void MincoS3::addEnergyGrad(double weight, Coefficients& grad_c, Eigen::VectorXd& grad_t) const {
  assert(grad_c.rows() == 6 * pieces_ && grad_t.size() == pieces_);
  if (grad_c.rows() != 6 * pieces_ || grad_t.size() != pieces_) return;
  for (int i = 0; i < pieces_; ++i) {
    const double t1 = T_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * i;
    const Eigen::RowVector3d c3 = coeffs_.row(r + 3), c4 = coeffs_.row(r + 4),
                             c5 = coeffs_.row(r + 5);
    grad_c.row(r + 3) += weight * (72.0 * t1 * c3 + 144.0 * t2 * c4 + 240.0 * t3 * c5);
    grad_c.row(r + 4) += weight * (144.0 * t2 * c3 + 384.0 * t3 * c4 + 720.0 * t4 * c5);
    grad_c.row(r + 5) += weight * (240.0 * t3 * c3 + 720.0 * t4 * c4 + 1440.0 * t5 * c5);
    grad_t[i] += weight * (36.0 * c3.squaredNorm() + 288.0 * c3.dot(c4) * t1 +
                           (576.0 * c4.squaredNorm() + 720.0 * c3.dot(c5)) * t2 +
                           2880.0 * c4.dot(c5) * t3 + 3600.0 * c5.squaredNorm() * t4);
  }
}

void MincoS3::propagateGrad(const Coefficients& grad_c, const Eigen::VectorXd& grad_t,
                            Eigen::Matrix3Xd& grad_q, Eigen::VectorXd& grad_t_total) {
  const int m = pieces_;
  assert(m >= 1 && grad_c.rows() == 6 * m && grad_t.size() == m);
  grad_q.resize(3, std::max(m - 1, 0));
  grad_t_total.resize(m);
  if (m < 1 || grad_c.rows() != 6 * m || grad_t.size() != m) {
    grad_q.setZero();
    grad_t_total.setZero();
    return;
  }

  // Step 1: M^T Lambda = dK/dC.
  adjoint_ = grad_c;
  system_.solveAdjoint(adjoint_);

  // Step 2: dK/dq_i is Lambda at the waypoint row of junction i.
  for (int i = 0; i < m - 1; ++i) grad_q.col(i) = adjoint_.row(6 * i + 5).transpose();

  // Step 3: dK/dT_i = g_T(i) - <Lambda_rows(i), d(rows(i) C)/dT_i>.
  grad_t_total = grad_t;
  for (int i = 0; i < m; ++i) {
    const auto c = coeffs_.middleRows<6>(6 * i);
    const double t = T_[i];
    const Eigen::RowVector3d vel = pieceDerivative(c, t, 1);
    const Eigen::RowVector3d acc = pieceDerivative(c, t, 2);
    const Eigen::RowVector3d jerk = pieceDerivative(c, t, 3);
    double dot = 0.0;
    if (i < m - 1) {
      const int r = 6 * i + 3;
      const Eigen::RowVector3d snap = pieceDerivative(c, t, 4);
      const Eigen::RowVector3d crackle = 120.0 * c.row(5);
      dot = adjoint_.row(r).dot(snap) + adjoint_.row(r + 1).dot(crackle) +
            (adjoint_.row(r + 2) + adjoint_.row(r + 3)).dot(vel) + adjoint_.row(r + 4).dot(acc) +
            adjoint_.row(r + 5).dot(jerk);
    } else {
      const int r = 6 * m - 3;
      dot = adjoint_.row(r).dot(vel) + adjoint_.row(r + 1).dot(acc) + adjoint_.row(r + 2).dot(jerk);
    }
    grad_t_total[i] -= dot;
  }
}

Eigen::Vector3d MincoS3::tailPositionGrad() const {
  if (pieces_ < 1) return Eigen::Vector3d::Zero();
  return adjoint_.row(6 * pieces_ - 3).transpose();
}

double timeFromTau(double tau) {
  if (tau > 0.0) return (0.5 * tau + 1.0) * tau + 1.0;
  return 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}

double tauFromTime(double T) {
  if (!(T > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (T > 1.0) return std::sqrt(2.0 * T - 1.0) - 1.0;
  return 1.0 - std::sqrt(2.0 / T - 1.0);
}

double timeGradTau(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double den = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (den * den);
}

}  // namespace flip::planning
