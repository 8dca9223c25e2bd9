// Fault motions and lead splicing for the agent process.
#include "flip/agent/motion.hpp"

#include "flip/planning/minco.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flip::agent {

namespace {

constexpr int kN = planning::Trajectory::kCoeffsPerPiece;

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

double unit(std::uint64_t draw) { return static_cast<double>(draw >> 11) * 0x1.0p-53; }

}  // namespace

planning::Trajectory hoverTrajectory(const Eigen::Vector3d& p, double t0, double duration) {
  planning::Coefficients c = planning::Coefficients::Zero(kN, 3);
  c.row(0) = p.transpose();
  return planning::Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

planning::Trajectory driftTrajectory(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double t0,
                                     double duration) {
  planning::Coefficients c = planning::Coefficients::Zero(kN, 3);
  c.row(0) = p.transpose();
  c.row(1) = v.transpose();
  return planning::Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

planning::Trajectory restToRestTrajectory(const Eigen::Matrix3d& state,
                                          const Eigen::Vector3d& target, double speed, double t0,
                                          double duration) {
  const double move = std::max(1.0, (target - state.col(0)).norm() / std::max(speed, 1e-3));
  Eigen::Matrix3d tail = Eigen::Matrix3d::Zero();
  tail.col(0) = target;
  planning::MincoS3 minco;
  minco.reset(state, tail, 1);
  minco.generate(Eigen::Matrix3Xd(3, 0), Eigen::VectorXd::Constant(1, move));
  const double hold = std::max(duration - move, planning::Trajectory::kMinPieceDuration * 2.0);
  planning::Coefficients c(2 * kN, 3);
  c.topRows(kN) = minco.coeffs();
  c.bottomRows(kN).setZero();
  c.row(kN) = target.transpose();
  Eigen::VectorXd T(2);
  T << move, hold;
  return planning::Trajectory(t0, T, c);
}

Eigen::Vector3d wanderTarget(const Eigen::Vector3d& centre, double radius, std::uint64_t seed,
                             std::uint64_t k) {
  const std::uint64_t a = splitmix(seed * 0x100000001B3ULL + 2 * k);
  const std::uint64_t b = splitmix(seed * 0x100000001B3ULL + 2 * k + 1);
  const double r = radius * std::sqrt(unit(a));
  const double phi = 2.0 * M_PI * unit(b);
  return centre + Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0.0);
}

planning::Trajectory spliceLead(const planning::Trajectory& traj, double t_from, double t_to,
                                const planning::Trajectory& next) {
  constexpr double kMin = 2.0 * planning::Trajectory::kMinPieceDuration;
  if (traj.empty() || !(t_to - t_from > kMin)) return next;
  std::vector<Eigen::Matrix<double, 6, 3>> pieces;
  std::vector<double> durations;
  double piece_start = traj.startTime();
  for (int i = 0; i < traj.pieceCount(); ++i) {
    const double T = traj.durations()[i];
    const double lo = std::max(t_from, piece_start), hi = std::min(t_to, piece_start + T);
    if (hi - lo > kMin) {
      const Eigen::Matrix<double, 6, 3> c = traj.coeffs().middleRows<kN>(kN * i);
      pieces.push_back(planning::shiftPiece(c, lo - piece_start));
      durations.push_back(hi - lo);
    }
    piece_start += T;
  }
  // Before the trajectory began, or after it ended, the agent holds where the trajectory does.
  const double covered_from = pieces.empty() ? t_to : std::max(t_from, traj.startTime());
  if (covered_from - t_from > kMin) {
    Eigen::Matrix<double, 6, 3> hold = Eigen::Matrix<double, 6, 3>::Zero();
    hold.row(0) = traj.position(0.0).transpose();
    pieces.insert(pieces.begin(), hold);
    durations.insert(durations.begin(), covered_from - t_from);
  }
  double covered = t_from;
  for (double d : durations) covered += d;
  if (t_to - covered > kMin) {
    Eigen::Matrix<double, 6, 3> hold = Eigen::Matrix<double, 6, 3>::Zero();
    hold.row(0) = traj.position(traj.duration()).transpose();
    pieces.push_back(hold);
    durations.push_back(t_to - covered);
  }
  const int m = static_cast<int>(pieces.size()) + next.pieceCount();
  if (m > planning::Trajectory::kMaxPieces || pieces.empty()) return next;
  planning::Coefficients c(kN * m, 3);
  Eigen::VectorXd T(m);
  for (size_t i = 0; i < pieces.size(); ++i) {
    c.middleRows<kN>(kN * static_cast<int>(i)) = pieces[i];
    T[static_cast<int>(i)] = durations[i];
  }
  const int offset = static_cast<int>(pieces.size());
  c.bottomRows(kN * next.pieceCount()) = next.coeffs();
  T.tail(next.pieceCount()) = next.durations();
  (void)offset;
  return planning::Trajectory(t_from, T, c);
}

}  // namespace flip::agent
