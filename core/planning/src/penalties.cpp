// Formation, obstacle, swarm and feasibility penalties with analytic gradients w.r.t. (C, T).
#include "flip/planning/penalties.hpp"

#include <algorithm>

namespace flip::planning {

namespace {

constexpr int kN = Trajectory::kCoeffsPerPiece;

// Powers-of-t basis rows for derivatives 0..4 at local time s.
struct Basis {
  Eigen::Matrix<double, 1, 6> b[5];
  explicit Basis(double s) {
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    b[0] << 1, s, s2, s3, s4, s5;
    b[1] << 0, 1, 2 * s, 3 * s2, 4 * s3, 5 * s4;
    b[2] << 0, 0, 2, 6 * s, 12 * s2, 20 * s3;
    b[3] << 0, 0, 0, 6, 24 * s, 60 * s2;
    b[4] << 0, 0, 0, 0, 24, 120 * s;
  }
};

// Cubic hinge: cost w x^3 and its derivative for x > 0.
inline double cubic(double x, double w, double* dcost_dx) {
  if (x <= 0.0) {
    *dcost_dx = 0.0;
    return 0.0;
  }
  *dcost_dx = 3.0 * w * x * x;
  return w * x * x * x;
}

}  // namespace

std::optional<StampPoint> locateStamp(const TrajectoryView& traj, double t_abs) {
  const int m = static_cast<int>(traj.durations.size());
  double r = t_abs - traj.start_time;
  if (m == 0 || r < 0.0) return std::nullopt;
  const double total = traj.durations.sum();
  StampPoint at;
  double offset = 0.0;
  at.past_end = r >= total;
  if (at.past_end) {
    at.piece = m - 1;
    offset = total - traj.durations[m - 1];
    r = total;
  } else {
    while (at.piece < m - 1 && r - offset > traj.durations[at.piece]) {
      offset += traj.durations[at.piece++];
    }
  }
  const Basis basis(r - offset);
  const auto c = traj.coeffs.middleRows<kN>(kN * at.piece);
  at.basis = basis.b[0];
  at.position = (basis.b[0] * c).transpose();
  at.velocity = (basis.b[1] * c).transpose();
  return at;
}

void addStampGradient(const TrajectoryView& traj, const StampPoint& at, const Eigen::Vector3d& g,
                      GradientSink grad) {
  grad.coeffs.middleRows<kN>(kN * at.piece) += at.basis.transpose() * g.transpose();
  if (at.past_end) {
    // p = p_M(T_M): only the last duration moves the end point (at fixed C).
    grad.durations[traj.durations.size() - 1] += g.dot(at.velocity);
  } else {
    // s = r - sum_{l < piece} T_l: each earlier duration shifts the local time back.
    for (int l = 0; l < at.piece; ++l) grad.durations[l] -= g.dot(at.velocity);
  }
}

double formationPenalty(const TrajectoryView& traj, const std::vector<FormationTarget>& targets,
                        double weight, double huber_m, GradientSink grad) {
  if (weight == 0.0) return 0.0;
  double cost = 0.0;
  for (const FormationTarget& target : targets) {
    const std::optional<StampPoint> at = locateStamp(traj, target.time);
    if (!at) continue;
    const Eigen::Vector3d err = at->position - target.position;
    const double e = err.norm();
    Eigen::Vector3d g;
    if (huber_m <= 0.0 || e <= huber_m) {
      cost += weight * e * e;
      g = 2.0 * weight * err;
    } else {
      cost += weight * (2.0 * huber_m * e - huber_m * huber_m);
      g = (2.0 * weight * huber_m / e) * err;
    }
    addStampGradient(traj, *at, g, grad);
  }
  return cost;
}

IntegralPenaltyBreakdown integralPenalties(const TrajectoryView& traj,
                                           const IntegralPenaltyParams& params,
                                           const DistanceField* field, const SwarmPredictor* swarm,
                                           GradientSink grad) {
  IntegralPenaltyBreakdown out;
  const int m = static_cast<int>(traj.durations.size());
  const int kappa = std::max(1, params.samples_per_piece);
  const bool use_obstacle = field != nullptr && params.obstacle_weight > 0.0;
  const bool use_swarm = swarm != nullptr && params.swarm_weight > 0.0 && swarm->usableCount() > 0;
  const bool use_feasibility = params.feasibility_weight > 0.0;
  const double inv_zs2 = 1.0 / (params.swarm_z_scale * params.swarm_z_scale);
  const double vmax2 = params.max_vel * params.max_vel;
  const double amax2 = params.max_acc * params.max_acc;
  const double jmax2 = params.max_jerk * params.max_jerk;

  double piece_start = traj.start_time;
  for (int i = 0; i < m; ++i) {
    const double T = traj.durations[i];
    const double dt = T / kappa;
    const auto c = traj.coeffs.middleRows<kN>(kN * i);
    double earlier_time_grad = 0.0;  // d(cost)/d(absolute sample time), summed over this piece
    for (int j = 0; j <= kappa; ++j) {
      const double s = dt * j;
      const double omega = (j == 0 || j == kappa) ? 0.5 : 1.0;
      const Basis basis(s);
      const Eigen::Vector3d p = (basis.b[0] * c).transpose();
      const Eigen::Vector3d v = (basis.b[1] * c).transpose();
      const Eigen::Vector3d a = (basis.b[2] * c).transpose();
      const Eigen::Vector3d jk = (basis.b[3] * c).transpose();
      const Eigen::Vector3d sn = (basis.b[4] * c).transpose();

      Eigen::Vector3d gp = Eigen::Vector3d::Zero(), gv = gp, ga = gp, gj = gp;
      double penalty = 0.0;
      double dpen_dtime = 0.0;  // partial w.r.t. the absolute time through the neighbours' motion
      double dx = 0.0;

      if (use_obstacle) {
        Eigen::Vector3d dgrad;
        const double d = field->distance(p, &dgrad);
        const double cost = cubic(params.obstacle_clearance - d, params.obstacle_weight, &dx);
        if (cost > 0.0) {
          out.obstacle += omega * dt * cost;
          penalty += cost;
          gp -= dx * dgrad;
        }
      }
      if (use_swarm) {
        const double t_abs = piece_start + s;
        swarm->forEachNear(
            t_abs, p, params.swarm_clearance * params.swarm_z_scale,
            [&](int /*slot*/, const Eigen::Vector3d& q, const Eigen::Vector3d& vq, double margin) {
              const Eigen::Vector3d d = p - q;
              const double e2 = d.x() * d.x() + d.y() * d.y() + d.z() * d.z() * inv_zs2;
              // A stale neighbour is owed its margin on top of the clearance.
              const double ci = params.swarm_clearance + margin;
              double de = 0.0;
              const double cost = cubic(ci * ci - e2, params.swarm_weight, &de);
              if (cost <= 0.0) return;
              out.swarm += omega * dt * cost;
              penalty += cost;
              const Eigen::Vector3d g(-2.0 * de * d.x(), -2.0 * de * d.y(),
                                      -2.0 * de * d.z() * inv_zs2);
              gp += g;
              dpen_dtime -= g.dot(vq);
            });
      }
      if (use_feasibility) {
        double cost = cubic(v.squaredNorm() - vmax2, params.feasibility_weight, &dx);
        gv += 2.0 * dx * v;
        double total = cost;
        cost = cubic(a.squaredNorm() - amax2, params.feasibility_weight, &dx);
        ga += 2.0 * dx * a;
        total += cost;
        cost = cubic(jk.squaredNorm() - jmax2, params.feasibility_weight, &dx);
        gj += 2.0 * dx * jk;
        total += cost;
        out.feasibility += omega * dt * total;
        penalty += total;
      }
      if (penalty == 0.0) continue;

      // cost += omega * (T / kappa) * P(sigma(j T / kappa), t0 + sum_{l<i} T_l + j T / kappa)
      auto gc = grad.coeffs.middleRows<kN>(kN * i);
      gc.noalias() +=
          (omega * dt) *
          (basis.b[0].transpose() * gp.transpose() + basis.b[1].transpose() * gv.transpose() +
           basis.b[2].transpose() * ga.transpose() + basis.b[3].transpose() * gj.transpose());
      const double alpha = static_cast<double>(j) / kappa;
      const double along = gp.dot(v) + gv.dot(a) + ga.dot(jk) + gj.dot(sn) + dpen_dtime;
      grad.durations[i] += omega * (penalty / kappa + dt * alpha * along);
      earlier_time_grad += omega * dt * dpen_dtime;
    }
    for (int l = 0; l < i; ++l) grad.durations[l] += earlier_time_grad;
    piece_start += T;
  }
  return out;
}

}  // namespace flip::planning
