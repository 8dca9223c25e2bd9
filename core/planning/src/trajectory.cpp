// Piecewise quintic evaluation (ascending-power coefficients, local time per piece).
#include "flip/planning/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace flip::planning {

const char* toString(TrajectoryCheck check) {
  switch (check) {
    case TrajectoryCheck::kOk:
      return "ok";
    case TrajectoryCheck::kNoPieces:
      return "no pieces";
    case TrajectoryCheck::kSizeMismatch:
      return "coefficient count is not 6 x 3 per piece";
    case TrajectoryCheck::kNonFinite:
      return "non-finite value";
    case TrajectoryCheck::kBadDuration:
      return "piece duration out of range";
  }
  return "unknown";
}

Trajectory::Trajectory(double start_time, Eigen::VectorXd durations, Coefficients coeffs)
    : start_time_(start_time), durations_(std::move(durations)), coeffs_(std::move(coeffs)) {
  total_ = durations_.size() > 0 ? durations_.sum() : 0.0;
}

TrajectoryCheck Trajectory::check() const {
  if (durations_.size() == 0) return TrajectoryCheck::kNoPieces;
  if (durations_.size() > kMaxPieces || coeffs_.rows() != kCoeffsPerPiece * durations_.size()) {
    return TrajectoryCheck::kSizeMismatch;
  }
  if (!std::isfinite(start_time_) || !durations_.allFinite() || !coeffs_.allFinite()) {
    return TrajectoryCheck::kNonFinite;
  }
  for (int i = 0; i < durations_.size(); ++i) {
    if (!(durations_[i] > kMinPieceDuration) || durations_[i] > kMaxPieceDuration) {
      return TrajectoryCheck::kBadDuration;
    }
  }
  return TrajectoryCheck::kOk;
}

Trajectory Trajectory::remainderFrom(double t_abs) const {
  if (empty() || !std::isfinite(t_abs) || t_abs >= endTime() - kMinPieceDuration) return {};
  if (t_abs <= start_time_) return *this;
  PieceTime pt = locate(t_abs - start_time_);
  if (durations_[pt.piece] - pt.local < kMinPieceDuration && pt.piece + 1 < pieceCount()) {
    ++pt.piece;  // at a piece's very end: start with the next one
    pt.local = 0.0;
  }
  const int keep = pieceCount() - pt.piece;
  Eigen::VectorXd durations = durations_.tail(keep);
  durations[0] -= pt.local;
  Coefficients coeffs = coeffs_.bottomRows(kCoeffsPerPiece * keep);
  const Eigen::Matrix<double, 6, 3> first = coeffs.topRows(kCoeffsPerPiece);
  coeffs.topRows(kCoeffsPerPiece) = shiftPiece(first, pt.local);
  return Trajectory(t_abs, std::move(durations), std::move(coeffs));
}

Eigen::Matrix<double, 6, 3> shiftPiece(const Eigen::Matrix<double, 6, 3>& c, double a) {
  // sum_j c_j (s + a)^j = sum_k s^k sum_{j >= k} C(j, k) a^(j - k) c_j.
  static constexpr double kBinomial[6][6] = {{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0},
                                             {1, 2, 1, 0, 0, 0}, {1, 3, 3, 1, 0, 0},
                                             {1, 4, 6, 4, 1, 0}, {1, 5, 10, 10, 5, 1}};
  Eigen::Matrix<double, 6, 3> out = Eigen::Matrix<double, 6, 3>::Zero();
  for (int j = 0; j < 6; ++j) {
    double power = 1.0;  // a^(j - k), k from j down to 0
    for (int k = j; k >= 0; --k) {
      out.row(k) += kBinomial[j][k] * power * c.row(j);
      power *= a;
    }
  }
  return out;
}

PieceTime Trajectory::locate(double t_rel) const {
  PieceTime pt;
  const int m = pieceCount();
  if (m == 0) return pt;
  if (!(t_rel > 0.0)) return pt;  // also catches NaN
  double t = t_rel;
  for (int i = 0; i < m; ++i) {
    if (t <= durations_[i] || i == m - 1) {
      pt.piece = i;
      pt.local = std::min(t, durations_[i]);
      return pt;
    }
    t -= durations_[i];
  }
  return pt;
}

Eigen::Matrix<double, 1, 6> basisRow(double t, int order) {
  // Falling factorials k! / (k - order)! for k = 0..5 and order = 0..5.
  static constexpr double kFactor[6][6] = {{1, 1, 1, 1, 1, 1},    {0, 1, 2, 3, 4, 5},
                                           {0, 0, 2, 6, 12, 20},  {0, 0, 0, 6, 24, 60},
                                           {0, 0, 0, 0, 24, 120}, {0, 0, 0, 0, 0, 120}};
  Eigen::Matrix<double, 1, 6> row = Eigen::Matrix<double, 1, 6>::Zero();
  if (order < 0 || order > 5) return row;
  double power = 1.0;  // t^(k - order)
  for (int k = order; k < 6; ++k) {
    row[k] = kFactor[order][k] * power;
    power *= t;
  }
  return row;
}

Eigen::Vector3d Trajectory::derivativeInPiece(int piece, double local, int order) const {
  // Horner's scheme on the order-th derivative (same value as basisRow(local, order) * piece rows,
  // without std::pow: this runs for every neighbour at every OFPS stamp and penalty sample).
  static constexpr double kFalling[6][6] = {{1, 1, 1, 1, 1, 1},    {0, 1, 2, 3, 4, 5},
                                            {0, 0, 2, 6, 12, 20},  {0, 0, 0, 6, 24, 60},
                                            {0, 0, 0, 0, 24, 120}, {0, 0, 0, 0, 0, 120}};
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  if (order < 0 || order >= kCoeffsPerPiece) return r;
  const int row0 = kCoeffsPerPiece * piece;
  for (int k = kCoeffsPerPiece - 1; k >= order; --k) {
    r = r * local + kFalling[order][k] * coeffs_.row(row0 + k).transpose();
  }
  return r;
}

Eigen::Vector3d Trajectory::derivative(double t_rel, int order) const {
  if (empty()) return Eigen::Vector3d::Zero();
  const PieceTime pt = locate(t_rel);
  return derivativeInPiece(pt.piece, pt.local, order);
}

Eigen::Matrix3d Trajectory::stateAt(double t_rel) const {
  Eigen::Matrix3d s;
  s.col(0) = derivative(t_rel, 0);
  s.col(1) = derivative(t_rel, 1);
  s.col(2) = derivative(t_rel, 2);
  return s;
}

Trajectory::Extremes Trajectory::extremes(double dt) const {
  Extremes e;
  if (empty() || !(dt > 0.0)) return e;
  for (int i = 0; i < pieceCount(); ++i) {
    const int steps = std::max(1, static_cast<int>(std::ceil(durations_[i] / dt)));
    for (int k = 0; k <= steps; ++k) {
      const double s = durations_[i] * k / steps;
      e.max_speed = std::max(e.max_speed, derivativeInPiece(i, s, 1).norm());
      e.max_acc = std::max(e.max_acc, derivativeInPiece(i, s, 2).norm());
      e.max_jerk = std::max(e.max_jerk, derivativeInPiece(i, s, 3).norm());
    }
  }
  return e;
}

}  // namespace flip::planning
