// Cost terms of FLIP's trajectory optimization (paper section IV-D, terms "as in Quan et al."):
// formation J_f (Eq. after IV-D: sum over stamps of ||p(t_m) - p#(t_m)||^2), obstacle clearance
// J_o, swarm reciprocal avoidance J_s, dynamic feasibility J_d. Every term returns its cost and
// ADDS its partial gradients w.r.t. the coefficients C (6M x 3) and the durations T (M) at fixed C;
// MincoS3::propagateGrad maps them to waypoints and durations.
#pragma once

#include "flip/planning/distance_field.hpp"
#include "flip/planning/swarm_predictor.hpp"
#include "flip/planning/trajectory.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace flip::planning {

// The trajectory being optimized: coefficients, durations, absolute start time (s).
struct TrajectoryView {
  const Coefficients& coeffs;
  const Eigen::VectorXd& durations;
  double start_time = 0.0;
};

// Where the gradients are accumulated (sized 6M x 3 and M by the caller).
struct GradientSink {
  Coefficients& coeffs;
  Eigen::VectorXd& durations;
};

// Where an absolute time stamp falls on the trajectory being optimized, for the terms evaluated at
// stamps (the formation terms). A stamp past the end takes the end position; the piece is located
// with the durations as they are, so the location moves with T.
struct StampPoint {
  int piece = 0;
  bool past_end = false;
  Eigen::Matrix<double, 1, 6> basis;  // 1, s, ..., s^5 at the local time s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};
// nullopt when the trajectory has no piece or t_abs is before its start (the stamp does not depend
// on it).
std::optional<StampPoint> locateStamp(const TrajectoryView& traj, double t_abs);
// Adds a stamp term's gradient g = dcost/dp(t_abs) into the (C, T) gradients: through the piece's
// coefficients, and through the durations that shift the stamp's local time (all earlier pieces;
// past the end only the last one, which moves the end point).
void addStampGradient(const TrajectoryView& traj, const StampPoint& at, const Eigen::Vector3d& g,
                      GradientSink grad);

// One optimal formation position: absolute time stamp and target position.
struct FormationTarget {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// J_f = weight * sum_m rho(||p(t_m - t0) - p#_m||), rho(e) = e^2 (the paper's squared distance)
// up to huber_m and 2 huber_m e - huber_m^2 beyond, so an agent far from its formation position is
// pulled with a bounded force rather than dragged through obstacles; huber_m <= 0 gives the plain
// square everywhere. Stamps past the end use the end position.
double formationPenalty(const TrajectoryView& traj, const std::vector<FormationTarget>& targets,
                        double weight, double huber_m, GradientSink grad);

struct IntegralPenaltyParams {
  int samples_per_piece = 8;  // kappa: constraint samples per piece (trapezoidal rule)
  // Obstacle: cubic penalty w (c - d)^3 while the signed distance d < c.
  double obstacle_weight = 1e4;     // mu_c (Table I)
  double obstacle_clearance = 0.5;  // c, m (Quan: 0.5)
  // Swarm: cubic penalty w (C^2 - e^2)^3 on the ellipsoidal distance
  // e^2 = dx^2 + dy^2 + (dz / z_scale)^2 while e^2 < C^2, C = swarm_clearance.
  double swarm_weight = 1e4;      // mu_s (Table I)
  double swarm_clearance = 0.75;  // C, m (Quan: 1.5 x 0.5)
  double swarm_z_scale = 2.0;     // vertical distances count 1 / z_scale (downwash ellipsoid)
  // Feasibility: cubic penalty w (|x|^2 - x_max^2)^3 on velocity, acceleration and jerk.
  double feasibility_weight = 100;  // mu_d (Table I)
  double max_vel = 1.5;             // m/s
  double max_acc = 6.0;             // m/s^2
  double max_jerk = 20.0;           // m/s^3
};

// Costs of the time-integral terms, before they are summed.
struct IntegralPenaltyBreakdown {
  double obstacle = 0.0;
  double swarm = 0.0;
  double feasibility = 0.0;
  double total() const { return obstacle + swarm + feasibility; }
};

// The obstacle, swarm and feasibility terms integrated over the trajectory with kappa + 1 samples
// per piece (end weights 1/2). `field` or `swarm` may be null to disable a term, as may a zero
// weight. The swarm term compares with each neighbour at the SAME absolute time, so it also has
// gradients w.r.t. the durations of all earlier pieces.
IntegralPenaltyBreakdown integralPenalties(const TrajectoryView& traj,
                                           const IntegralPenaltyParams& params,
                                           const DistanceField* field, const SwarmPredictor* swarm,
                                           GradientSink grad);

}  // namespace flip::planning
