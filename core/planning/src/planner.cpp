// One FLIP planning cycle: local target, initial guess, OFPS, L-BFGS over MINCO, fine check.
#include "flip/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace flip::planning {

namespace {
// A neighbour predicted to move less than this over the formation horizon counts as static (m).
constexpr double kStaticAgentTravel = 0.5;
// How far the optimized trajectory is assumed to stray from its initial guess when neighbours are
// culled for the swarm term (m); the final check sees every neighbour regardless.
constexpr double kGuessDeviation = 2.5;
}  // namespace

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kHolding:
      return "holding";
    case PlanStatus::kInvalidInput:
      return "invalid input";
    case PlanStatus::kOptimizerFailed:
      return "optimizer failed";
    case PlanStatus::kNonFinite:
      return "non-finite trajectory";
    case PlanStatus::kLimitsViolated:
      return "limits violated";
    case PlanStatus::kObstacleCollision:
      return "obstacle collision";
    case PlanStatus::kAgentCollision:
      return "agent collision";
  }
  return "unknown";
}

Status validateParams(const PlannerParams& p) {
  std::ostringstream errors;
  auto positive = [&](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      errors << "planner." << name << ": must be a finite number > 0, got " << v << "\n";
  };
  auto nonNegative = [&](const char* name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      errors << "planner." << name << ": must be a finite number >= 0, got " << v << "\n";
  };
  positive("max_vel", p.max_vel);
  positive("max_acc", p.max_acc);
  positive("max_jerk", p.max_jerk);
  positive("cruise_speed", p.cruise_speed);
  if (p.cruise_speed > p.max_vel)
    errors << "planner.cruise_speed: must not exceed max_vel (" << p.max_vel << "), got "
           << p.cruise_speed << "\n";
  positive("horizon_m", p.horizon_m);
  positive("piece_length_m", p.piece_length_m);
  if (p.max_pieces < 2 || p.max_pieces > Trajectory::kMaxPieces)
    errors << "planner.max_pieces: must be in [2, " << Trajectory::kMaxPieces << "], got "
           << p.max_pieces << "\n";
  if (p.samples_per_piece < 1 || p.samples_per_piece > 64)
    errors << "planner.samples_per_piece: must be in [1, 64], got " << p.samples_per_piece << "\n";
  nonNegative("w_formation", p.w_formation);
  nonNegative("w_effort", p.w_effort);
  nonNegative("w_time", p.w_time);
  nonNegative("w_obstacle", p.w_obstacle);
  nonNegative("w_swarm", p.w_swarm);
  nonNegative("w_feasibility", p.w_feasibility);
  nonNegative("formation_huber_m", p.formation_huber_m);
  nonNegative("obstacle_clearance", p.obstacle_clearance);
  nonNegative("swarm_clearance", p.swarm_clearance);
  positive("swarm_z_scale", p.swarm_z_scale);
  positive("agent_radius", p.agent_radius);
  if (p.formation_stamps < 1 || p.formation_stamps > 1000)
    errors << "planner.formation_stamps: must be in [1, 1000], got " << p.formation_stamps << "\n";
  positive("formation_stamp_dt", p.formation_stamp_dt);
  positive("validation_dt", p.validation_dt);
  nonNegative("limit_tolerance", p.limit_tolerance);
  positive("goal_tolerance_m", p.goal_tolerance_m);
  positive("hold_duration_s", p.hold_duration_s);
  positive("replan_period_s", p.replan_period_s);
  nonNegative("replan_lead_s", p.replan_lead_s);
  if (!(p.ofps.ransac.inlier_threshold_m > 0.0))
    errors << "planner.ransac_threshold: must be > 0, got " << p.ofps.ransac.inlier_threshold_m
           << "\n";
  if (!(p.ofps.ransac.confidence > 0.0 && p.ofps.ransac.confidence < 1.0))
    errors << "planner.ransac_confidence: must be in (0, 1), got " << p.ofps.ransac.confidence
           << "\n";
  if (p.ofps.ransac.max_iterations < 1)
    errors << "planner.ransac_max_iterations: must be >= 1, got " << p.ofps.ransac.max_iterations
           << "\n";
  const std::string text = errors.str();
  if (text.empty()) return Status::success();
  return Error{text.substr(0, text.size() - 1)};
}

// The fixed data of one cycle, shared by the cost callback.
struct Planner::Problem {
  double t0 = 0.0;
  Eigen::Matrix3d head = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d tail = Eigen::Matrix3d::Zero();
  int pieces = 2;
  Eigen::Matrix3Xd q0;  // initial inner waypoints
  Eigen::VectorXd T0;   // initial durations
  std::vector<FormationTarget> targets;
  const DistanceField* field = nullptr;
  const SwarmPredictor* swarm = nullptr;
  const std::vector<Neighbor>* neighbors = nullptr;
  IntegralPenaltyParams integral;
  double w_formation = 0.0;
  // Last evaluated breakdown (for diagnostics).
  IntegralPenaltyBreakdown last_penalties;
  double last_formation = 0.0;
};

Planner::Planner(PlannerParams params, PlannerClock clock)
    : params_(params), clock_(clock), path_search_(params_.path_search) {}

bool Planner::checkInput(const PlannerInput& in) const {
  if (!std::isfinite(in.start_time) || !in.start_state.allFinite() || !in.goal.allFinite())
    return false;
  if (in.desired_formation != nullptr) {
    const auto& f = *in.desired_formation;
    if (!f.allFinite() || in.self_slot < 0 || in.self_slot >= f.cols()) return false;
  }
  return validateParams(params_).ok();
}

PlanResult Planner::hold(const PlannerInput& in) {
  PlanResult result;
  Eigen::Matrix3d tail = Eigen::Matrix3d::Zero();
  tail.col(0) = in.goal;
  minco_.reset(in.start_state, tail, 1);
  Eigen::VectorXd T = Eigen::VectorXd::Constant(1, params_.hold_duration_s);
  minco_.generate(Eigen::Matrix3Xd(3, 0), T);
  result.trajectory = minco_.trajectory(in.start_time);
  result.status = PlanStatus::kHolding;
  result.diagnostics.pieces = 1;
  return result;
}

PathStatus Planner::initialGuess(const PlannerInput& in, Problem& pb) {
  const Eigen::Vector3d p0 = in.start_state.col(0);
  const Eigen::Vector3d to_goal = in.goal - p0;
  const double dist = to_goal.norm();
  const bool local = dist > params_.horizon_m;
  const Eigen::Vector3d dir = to_goal / std::max(dist, 1e-9);
  Eigen::Vector3d target = local ? Eigen::Vector3d(p0 + params_.horizon_m * dir) : in.goal;

  // Neighbours that will not move out of the way (hovering, stuck, holding at their goal) are
  // obstacles for the front end; moving ones are left to the swarm term.
  std::vector<Eigen::Vector3d> static_agents;
  const double look_ahead = params_.formation_stamps * params_.formation_stamp_dt;
  for (const Neighbor& nb : in.neighbors) {
    if (nb.trajectory == nullptr || !isFresh(*nb.trajectory, in.start_time, params_.prediction))
      continue;
    const auto a = predictPosition(*nb.trajectory, in.start_time, params_.prediction);
    const auto b = predictPosition(*nb.trajectory, in.start_time + look_ahead, params_.prediction);
    if (a && b && (*a - *b).norm() < kStaticAgentTravel &&
        (*a - p0).norm() < params_.horizon_m + 2.0) {
      static_agents.push_back(*a);
    }
  }
  const bool any_static = !static_agents.empty();
  const SpheresOverField guide(in.field, std::move(static_agents), params_.swarm_clearance);

  std::vector<Eigen::Vector3d> path{p0, target};
  PathStatus path_status = PathStatus::kStraightLine;
  if (in.field != nullptr || any_static) {
    const PathResult found = path_search_.search(guide, p0, target);
    path_status = found.status;
    if (found.status == PathStatus::kOk || found.status == PathStatus::kStraightLine)
      path = found.points;
  }
  target = path.back();

  // Arc-length resampling of the path into M pieces.
  std::vector<double> cum{0.0};
  for (size_t i = 1; i < path.size(); ++i)
    cum.push_back(cum.back() + (path[i] - path[i - 1]).norm());
  const double length = std::max(cum.back(), 1e-3);
  pb.pieces = std::clamp(static_cast<int>(std::ceil(length / params_.piece_length_m)), 2,
                         params_.max_pieces);
  auto pointAt = [&](double s) {
    size_t k = 1;
    while (k + 1 < cum.size() && cum[k] < s) ++k;
    const double seg = std::max(cum[k] - cum[k - 1], 1e-12);
    const double u = std::clamp((s - cum[k - 1]) / seg, 0.0, 1.0);
    return Eigen::Vector3d(path[k - 1] + u * (path[k] - path[k - 1]));
  };
  pb.q0.resize(3, pb.pieces - 1);
  for (int i = 1; i < pb.pieces; ++i) pb.q0.col(i - 1) = pointAt(length * i / pb.pieces);
  pb.T0.resize(pb.pieces);
  const double speed = params_.cruise_speed;
  for (int i = 0; i < pb.pieces; ++i) pb.T0[i] = std::max(0.2, length / pb.pieces / speed);
  // Starting slow costs time: lengthen the first piece a little.
  pb.T0[0] += 0.5 * std::max(0.0, speed - in.start_state.col(1).norm()) / speed * pb.T0[0];

  pb.head = in.start_state;
  pb.tail.setZero();
  pb.tail.col(0) = target;
  if (local) {
    const Eigen::Vector3d end_dir = (path.back() - path[path.size() - 2]).normalized();
    pb.tail.col(1) = speed * (end_dir.allFinite() ? end_dir : dir);
  }
  return path_status;
}

double Planner::cost(const Eigen::VectorXd& x, Eigen::VectorXd& grad, Problem& pb) {
  const int m = pb.pieces;
  for (int i = 0; i < m - 1; ++i) waypoints_.col(i) = x.segment<3>(3 * i);
  for (int i = 0; i < m; ++i) durations_[i] = timeFromTau(x[3 * (m - 1) + i]);
  minco_.generate(waypoints_, durations_);

  grad_c_.setZero();
  grad_t_.setZero();
  double total = params_.w_effort * minco_.energy();
  minco_.addEnergyGrad(params_.w_effort, grad_c_, grad_t_);

  const TrajectoryView view{minco_.coeffs(), durations_, pb.t0};
  GradientSink sink{grad_c_, grad_t_};
  pb.last_penalties = integralPenalties(view, pb.integral, pb.field, pb.swarm, sink);
  pb.last_formation =
      formationPenalty(view, pb.targets, pb.w_formation, params_.formation_huber_m, sink);
  total += pb.last_penalties.total() + pb.last_formation;

  minco_.propagateGrad(grad_c_, grad_t_, grad_q_, grad_t_total_);
  total += params_.w_time * durations_.sum();
  for (int i = 0; i < m - 1; ++i) grad.segment<3>(3 * i) = grad_q_.col(i);
  for (int i = 0; i < m; ++i) {
    const double tau = x[3 * (m - 1) + i];
    grad[3 * (m - 1) + i] = (grad_t_total_[i] + params_.w_time) * timeGradTau(tau);
  }
  return total;
}

PlanStatus Planner::validate(const Trajectory& traj, const Problem& pb,
                             PlanDiagnostics& diag) const {
  if (traj.check() != TrajectoryCheck::kOk) return PlanStatus::kNonFinite;
  const double dt = params_.validation_dt;
  const int steps = std::max(1, static_cast<int>(std::ceil(traj.duration() / dt)));
  double max_speed = 0.0, max_acc = 0.0;
  double min_obstacle = pb.field != nullptr ? 1e9 : 1e3;
  double min_agent = 1e3;
  for (int k = 0; k <= steps; ++k) {
    const double t = traj.duration() * k / steps;
    const Eigen::Vector3d p = traj.position(t);
    max_speed = std::max(max_speed, traj.velocity(t).norm());
    max_acc = std::max(max_acc, traj.acceleration(t).norm());
    if (pb.field != nullptr) min_obstacle = std::min(min_obstacle, pb.field->distance(p, nullptr));
    pb.swarm->forEachNear(
        pb.t0 + t, p, 2.0 * params_.agent_radius + 1.0,
        [&](int, const Eigen::Vector3d& q, const Eigen::Vector3d&) {
          min_agent = std::min(min_agent, (p - q).norm());
        },
        /*include_far=*/true);
  }
  diag.max_speed = max_speed;
  diag.min_obstacle_distance = min_obstacle;
  diag.min_agent_distance = min_agent;
  const double tol = 1.0 + params_.limit_tolerance;
  if (max_speed > params_.max_vel * tol || max_acc > params_.max_acc * tol)
    return PlanStatus::kLimitsViolated;
  if (min_obstacle < params_.agent_radius) return PlanStatus::kObstacleCollision;
  if (min_agent < 2.0 * params_.agent_radius) return PlanStatus::kAgentCollision;
  return PlanStatus::kOk;
}

PlanResult Planner::plan(const PlannerInput& in) {
  if (!checkInput(in)) return PlanResult{};
  const Eigen::Vector3d p0 = in.start_state.col(0);
  if ((in.goal - p0).norm() < params_.goal_tolerance_m && in.start_state.col(1).norm() < 0.2) {
    return hold(in);
  }
  const double t_begin = now();
  PlanResult result;
  PlanDiagnostics& diag = result.diagnostics;
  Problem pb;
  pb.t0 = in.start_time;
  pb.field = in.field;
  pb.neighbors = &in.neighbors;

  // 1. OFPS over the formation stamps (paper Eq. 7-10), own agent excluded.
  if (params_.formation_enabled && in.desired_formation != nullptr) {
    std::vector<double> stamps(params_.formation_stamps + 1);
    for (int m = 0; m <= params_.formation_stamps; ++m)
      stamps[m] = in.start_time + m * params_.formation_stamp_dt;
    result.ofps = computeOfps(*in.desired_formation, in.self_slot, in.neighbors, stamps,
                              params_.prediction, params_.ofps, &ofps_state_);
    double inliers = 0.0;
    for (const OfpsStamp& s : result.ofps.stamps) {
      if (!s.valid) continue;
      pb.targets.push_back({s.time, s.ofp});
      inliers += s.inliers;
    }
    diag.ofps_valid_stamps = static_cast<int>(pb.targets.size());
    diag.ofps_mean_inliers = pb.targets.empty() ? 0.0 : inliers / pb.targets.size();
  }
  const double t_ofps = now();
  diag.ofps_ms = 1e3 * (t_ofps - t_begin);

  // 2. Initial guess: local target and (if blocked) an A* path.
  diag.path_status = initialGuess(in, pb);
  diag.pieces = pb.pieces;

  // 3. Others' predicted motion over a generous window around the new trajectory.
  const double window = 1.5 * pb.T0.sum() + 1.0;  // the optimizer rarely stretches time beyond this
  swarm_.build(in.neighbors, in.start_time, in.start_time + window, params_.prediction);
  pb.swarm = &swarm_;
  diag.neighbors_usable = swarm_.usableCount();

  pb.integral.samples_per_piece = params_.samples_per_piece;
  pb.integral.obstacle_weight = params_.w_obstacle;
  pb.integral.obstacle_clearance = params_.obstacle_clearance;
  pb.integral.swarm_weight = params_.w_swarm;
  pb.integral.swarm_clearance = params_.swarm_clearance;
  pb.integral.swarm_z_scale = params_.swarm_z_scale;
  pb.integral.feasibility_weight = params_.w_feasibility;
  pb.integral.max_vel = params_.max_vel;
  pb.integral.max_acc = params_.max_acc;
  pb.integral.max_jerk = params_.max_jerk;
  pb.w_formation = params_.formation_enabled ? params_.w_formation : 0.0;

  // 4. L-BFGS over x = [q (3(M-1)), tau (M)]; a failed fine check retries once with the
  //    violated term weighted up.
  const int m = pb.pieces;
  minco_.reset(pb.head, pb.tail, m);
  grad_c_.setZero(6 * m, 3);
  grad_t_.setZero(m);
  grad_t_total_.setZero(m);
  durations_.setZero(m);
  waypoints_.setZero(3, m - 1);
  grad_q_.setZero(3, m - 1);
  Eigen::VectorXd x(4 * m - 3);
  for (int i = 0; i < m - 1; ++i) x.segment<3>(3 * i) = pb.q0.col(i);
  for (int i = 0; i < m; ++i) x[3 * (m - 1) + i] = tauFromTime(pb.T0[i]);
  // Only neighbours that come near the initial guess take part in the swarm term.
  minco_.generate(pb.q0, pb.T0);
  const double cull_radius = params_.swarm_clearance * params_.swarm_z_scale + kGuessDeviation;
  swarm_.keepNear(minco_.trajectory(in.start_time), cull_radius);

  PlanStatus status = PlanStatus::kOptimizerFailed;
  for (int attempt = 0; attempt < 2; ++attempt) {
    ++diag.attempts;
    const LbfgsResult opt = lbfgsMinimize(
        x, [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) { return cost(xx, g, pb); },
        params_.lbfgs);
    diag.lbfgs_status = opt.status;
    diag.iterations += opt.iterations;
    diag.evaluations += opt.evaluations;
    diag.cost = opt.cost;
    if (!isUsable(opt.status)) {
      status = PlanStatus::kOptimizerFailed;
      break;
    }
    Eigen::VectorXd g(x.size());
    diag.cost = cost(x, g, pb);  // re-evaluate at the final point: MINCO holds x's trajectory
    diag.penalties = pb.last_penalties;
    diag.formation_cost = pb.last_formation;
    result.trajectory = minco_.trajectory(in.start_time);
    status = validate(result.trajectory, pb, diag);
    if (status == PlanStatus::kObstacleCollision) {
      pb.integral.obstacle_weight *= 4.0;
      pb.integral.samples_per_piece *= 3;
    } else if (status == PlanStatus::kAgentCollision) {
      // Usually a close pass that fell between two samples of a stretched piece: sample densely,
      // and consider the neighbours near the failed trajectory too.
      pb.integral.swarm_weight *= 4.0;
      pb.integral.samples_per_piece *= 3;
      swarm_.keepNear(result.trajectory, cull_radius);
    } else if (status == PlanStatus::kLimitsViolated) {
      pb.integral.feasibility_weight *= 10.0;
    } else {
      break;
    }
  }
  result.status = status;
  diag.optimize_ms = 1e3 * (now() - t_ofps);
  return result;
}

}  // namespace flip::planning
