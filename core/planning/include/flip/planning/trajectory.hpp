// Piecewise quintic trajectory in 3D, the representation MINCO (s = 3) produces and agents
// broadcast. Coefficient order, everywhere in the project: piece i occupies rows 6i..6i+5 of a (6M
// x 3) matrix, row 6i+k holding the coefficient of t^k (ascending powers) for x, y, z; t is local
// to the piece.
#pragma once

#include <Eigen/Core>

#include <string>

namespace flip::planning {

using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // 6M x 3, ascending powers

// Where an absolute or relative time falls on the trajectory.
struct PieceTime {
  int piece = 0;       // 0..M-1
  double local = 0.0;  // seconds since the start of that piece, clamped to [0, T_piece]
};

enum class TrajectoryCheck {
  kOk,
  kNoPieces,      // zero pieces
  kSizeMismatch,  // coefficient rows != 6 * durations
  kNonFinite,     // a NaN or infinity in start time, durations or coefficients
  kBadDuration,   // a duration <= kMinPieceDuration or > kMaxPieceDuration
};
const char* toString(TrajectoryCheck check);

// The quintic c (6 x 3, ascending powers) re-expanded about s = a: the coefficients of p(s + a).
Eigen::Matrix<double, 6, 3> shiftPiece(const Eigen::Matrix<double, 6, 3>& c, double a);

class Trajectory {
 public:
  static constexpr int kCoeffsPerPiece = 6;
  static constexpr double kMinPieceDuration = 1e-3;  // s
  static constexpr double kMaxPieceDuration = 1e3;   // s
  static constexpr int kMaxPieces = 64;

  Trajectory() = default;
  // Does not validate; call check() on data from outside.
  Trajectory(double start_time, Eigen::VectorXd durations, Coefficients coeffs);

  // Validates sizes, finiteness and durations (see TrajectoryCheck).
  TrajectoryCheck check() const;

  bool empty() const { return durations_.size() == 0; }
  int pieceCount() const { return static_cast<int>(durations_.size()); }
  double startTime() const { return start_time_; }  // absolute, s on the simulation clock
  double duration() const { return total_; }        // s
  double endTime() const { return start_time_ + total_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  const Coefficients& coeffs() const { return coeffs_; }
  void setStartTime(double t) { start_time_ = t; }

  // Relative time (since startTime) -> piece and local time; clamps to [0, duration].
  PieceTime locate(double t_rel) const;

  // The same motion from absolute time t_abs on, as a trajectory starting there (the piece that
  // contains t_abs re-expanded about it, the later pieces unchanged). Empty when t_abs is not
  // before the end by more than kMinPieceDuration; the whole trajectory when t_abs precedes it.
  Trajectory remainderFrom(double t_abs) const;

  // Derivative `order` (0..5) at relative time t_rel, clamped to the trajectory.
  Eigen::Vector3d derivative(double t_rel, int order) const;
  Eigen::Vector3d derivativeInPiece(int piece, double local, int order) const;

  Eigen::Vector3d position(double t_rel) const { return derivative(t_rel, 0); }
  Eigen::Vector3d velocity(double t_rel) const { return derivative(t_rel, 1); }
  Eigen::Vector3d acceleration(double t_rel) const { return derivative(t_rel, 2); }
  Eigen::Vector3d jerk(double t_rel) const { return derivative(t_rel, 3); }

  // Absolute-time convenience (simulation clock seconds), clamped to the trajectory.
  Eigen::Vector3d positionAt(double t_abs) const { return position(t_abs - start_time_); }
  Eigen::Vector3d velocityAt(double t_abs) const { return velocity(t_abs - start_time_); }

  // p, v, a at relative time t_rel as the columns of a 3x3 matrix (MINCO's boundary state).
  Eigen::Matrix3d stateAt(double t_rel) const;

  // Maximum speed, acceleration and jerk norms over a uniform sampling every `dt` seconds.
  struct Extremes {
    double max_speed = 0.0;
    double max_acc = 0.0;
    double max_jerk = 0.0;
  };
  Extremes extremes(double dt) const;

 private:
  double start_time_ = 0.0;
  double total_ = 0.0;
  Eigen::VectorXd durations_;
  Coefficients coeffs_;
};

// Basis row of derivative `order` of [1, t, ..., t^5] at t: beta^(order)(t).
Eigen::Matrix<double, 1, 6> basisRow(double t, int order);

}  // namespace flip::planning
