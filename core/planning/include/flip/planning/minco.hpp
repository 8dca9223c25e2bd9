// MINCO for s = 3 (minimum jerk, quintic pieces): the O(M) banded map (q, T) -> C, the jerk energy
// with its partial gradients, and the adjoint that carries cost gradients w.r.t. (C, T) back to
// (q, T). Wang et al., "Geometrically constrained trajectory optimization for multicopters", T-RO
// 2022; FLIP paper section IV-C. Coefficient order: see trajectory.hpp (ascending powers).
#pragma once

#include "flip/planning/trajectory.hpp"

#include <Eigen/Core>

#include <vector>

namespace flip::planning {

class MincoS3 {
 public:
  // head, tail: 3x3 with columns position, velocity, acceleration. Sizes all buffers for `pieces`
  // (>= 1); later generate() calls with the same piece count allocate nothing.
  void reset(const Eigen::Matrix3d& head, const Eigen::Matrix3d& tail, int pieces);

  // q: 3 x (pieces-1) inner waypoints; T: pieces durations, each > 0. Fills the banded system
  // M(T) C = b(q), factorizes it (banded LU without pivoting) and solves for C. Sizes that do not
  // match reset() are a programmer error: a debug assert, and ignored (C unchanged) in release.
  void generate(const Eigen::Matrix3Xd& q, const Eigen::VectorXd& T);

  int pieces() const { return pieces_; }
  const Coefficients& coeffs() const { return coeffs_; }
  const Eigen::VectorXd& durations() const { return T_; }
  const Eigen::Matrix3d& head() const { return head_; }
  const Eigen::Matrix3d& tail() const { return tail_; }
  Trajectory trajectory(double start_time) const { return Trajectory(start_time, T_, coeffs_); }

  // Jerk energy J = sum_i int_0^{T_i} ||p_i'''(t)||^2 dt.
  double energy() const;
  // Adds weight * dJ/dC (6M x 3) and weight * dJ/dT (M) at fixed C into the outputs.
  void addEnergyGrad(double weight, Coefficients& grad_c, Eigen::VectorXd& grad_t) const;

  // Adjoint propagation. Given the partials of a total cost K(C(q,T), T): grad_c = dK/dC and
  // grad_t = dK/dT at fixed C, writes the total gradients dK/dq (3 x (M-1)) and dK/dT (M).
  // Solves M^T Lambda = grad_c with the factors of the last generate().
  void propagateGrad(const Coefficients& grad_c, const Eigen::VectorXd& grad_t,
                     Eigen::Matrix3Xd& grad_q, Eigen::VectorXd& grad_t_total);

  // Also dK/d(tail position) from the same adjoint (for a free end point); valid after
  // propagateGrad(). Row 6M-3 of Lambda.
  Eigen::Vector3d tailPositionGrad() const;

 private:
  // Banded matrix, lower = upper bandwidth 6, stored by diagonals; LU in place, no pivoting.
  class BandedSystem {
   public:
    void reset(int n, int lower, int upper);
    void setZero();
    double& operator()(int i, int j);
    void factorizeLU();
    // In place: b <- A^{-1} b, and b <- A^{-T} b.
    void solve(Eigen::Ref<Eigen::MatrixXd> b) const;
    void solveAdjoint(Eigen::Ref<Eigen::MatrixXd> b) const;

   private:
    int n_ = 0, lower_ = 0, upper_ = 0;
    std::vector<double> data_;
  };

  int pieces_ = 0;
  Eigen::Matrix3d head_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d tail_ = Eigen::Matrix3d::Zero();
  Eigen::VectorXd T_;
  BandedSystem system_;
  Coefficients coeffs_;      // 6M x 3; holds b(q) before the in-place solve
  Eigen::MatrixXd adjoint_;  // 6M x 3, Lambda of the last propagateGrad()
};

// Time diffeomorphism tau (unconstrained) <-> T > 0, C1 at tau = 0 with T(0) = 1:
// T = tau > 0 ? tau^2/2 + tau + 1 : 1 / (tau^2/2 - tau + 1).
double timeFromTau(double tau);
// Inverse map; NaN when T <= 0 or T is NaN (no tau exists).
double tauFromTime(double T);
// dT/dtau.
double timeGradTau(double tau);

}  // namespace flip::planning
