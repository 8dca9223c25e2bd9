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
// A detour's guide-path search: its box grows by this around start and goal (m), and it may
// expand this many cells (a 40 m x 16 m x 6 m box at 0.3 m has 140 thousand).
constexpr double kDetourMargin = 8.0;
// How much closer than it starts a trajectory that starts inside a clearance may get (m).
constexpr double kStartSlack = 0.01;
// How far an evasive stop moves its rest point (m).
constexpr double kEvasion = 0.6;
constexpr int kDetourExpansions = 250000;

// The first `length` metres of a polyline (all of it when shorter).
std::vector<Eigen::Vector3d> truncated(const std::vector<Eigen::Vector3d>& path, double length) {
  std::vector<Eigen::Vector3d> out{path.front()};
  double left = length;
  for (size_t i = 1; i < path.size() && left > 0.0; ++i) {
    const Eigen::Vector3d step = path[i] - path[i - 1];
    const double n = step.norm();
    if (n <= left) {
      out.push_back(path[i]);
      left -= n;
    } else {
      out.push_back(path[i - 1] + step * (left / n));
      left = 0.0;
    }
  }
  return out;
}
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
    case PlanStatus::kWithoutFormation:
      return "without formation";
    case PlanStatus::kStopping:
      return "stopping";
    case PlanStatus::kContinuing:
      return "continuing";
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
  if (p.repeat_count < 0 || p.repeat_count > 20)
    errors << "planner.repeat_count: must be in [0, 20], got " << p.repeat_count << "\n";
  positive("repeat_interval_s", p.repeat_interval_s);
  nonNegative("repeat_deviation_m", p.repeat_deviation_m);
  nonNegative("conflict_horizon_s", p.conflict_horizon_s);
  if (!(p.ofps.ransac.inlier_threshold_m > 0.0))
    errors << "planner.ransac_threshold: must be > 0, got " << p.ofps.ransac.inlier_threshold_m
           << "\n";
  if (!(p.ofps.ransac.confidence > 0.0 && p.ofps.ransac.confidence < 1.0))
    errors << "planner.ransac_confidence: must be in (0, 1), got " << p.ofps.ransac.confidence
           << "\n";
  if (p.ofps.ransac.max_iterations < 1)
    errors << "planner.ransac_max_iterations: must be >= 1, got " << p.ofps.ransac.max_iterations
           << "\n";
  positive("prediction_max_age_s", p.prediction.max_age_s);
  nonNegative("prediction_stale_margin_after_s", p.prediction.stale_margin_after_s);
  nonNegative("prediction_stale_margin_rate_mps", p.prediction.stale_margin_rate_mps);
  nonNegative("prediction_stale_margin_max_m", p.prediction.stale_margin_max_m);
  if (p.lbfgs.max_iterations < 1)
    errors << "planner.lbfgs_max_iterations: must be >= 1, got " << p.lbfgs.max_iterations << "\n";
  nonNegative("laplacian_weight", p.laplacian.weight);
  if (!(p.laplacian.edge_fraction > 0.0 && p.laplacian.edge_fraction <= 1.0))
    errors << "planner.laplacian_edge_fraction: must be in (0, 1], got "
           << p.laplacian.edge_fraction << "\n";
  positive("laplacian_clique_tolerance_m", p.laplacian.consistency.tolerance_m);
  const std::string text = errors.str();
  if (text.empty()) return Status::success();
  return Error{text.substr(0, text.size() - 1)};
}

// The fixed data of one cycle, shared by the cost callback.
struct Planner::Problem {
  PlanCostSetup cost;   // t0, head, tail, pieces, targets, weights, field, swarm
  Eigen::Matrix3Xd q0;  // initial inner waypoints
  Eigen::VectorXd T0;   // initial durations
  bool detour = false;  // the guide path goes to the goal (PlannerInput::detour)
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
    if (nb.trajectory == nullptr || nb.trajectory->empty()) continue;
    const auto a = predictPosition(*nb.trajectory, in.start_time);
    const auto b = predictPosition(*nb.trajectory, in.start_time + look_ahead);
    if (a && b && (*a - *b).norm() < kStaticAgentTravel &&
        (*a - p0).norm() < params_.horizon_m + 2.0) {
      static_agents.push_back(*a);
    }
  }
  const bool any_static = !static_agents.empty();
  const SpheresOverField guide(in.field, std::move(static_agents), params_.swarm_clearance);

  std::vector<Eigen::Vector3d> path{p0, target};
  PathStatus path_status = PathStatus::kStraightLine;
  bool detoured = false;
  if (in.detour && (in.field != nullptr || any_static)) {
    // A stalled agent: the guide path to the goal itself, over a wider box; the local target
    // lies on it, at most a horizon away.
    PathSearchParams wide = params_.path_search;
    wide.margin_m = std::max(wide.margin_m, kDetourMargin);
    wide.max_expansions = std::max(wide.max_expansions, kDetourExpansions);
    path_search_.setParams(wide);
    const PathResult found = path_search_.search(guide, p0, in.goal);
    path_search_.setParams(params_.path_search);
    if (found.status == PathStatus::kOk || found.status == PathStatus::kStraightLine) {
      path = truncated(found.points, params_.horizon_m);
      path_status = found.status;
      detoured = true;
    }
  }
  pb.detour = detoured;
  if (!detoured && (in.field != nullptr || any_static)) {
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
  const int pieces = std::clamp(static_cast<int>(std::ceil(length / params_.piece_length_m)), 2,
                                params_.max_pieces);
  pb.cost.pieces = pieces;
  auto pointAt = [&](double s) {
    size_t k = 1;
    while (k + 1 < cum.size() && cum[k] < s) ++k;
    const double seg = std::max(cum[k] - cum[k - 1], 1e-12);
    const double u = std::clamp((s - cum[k - 1]) / seg, 0.0, 1.0);
    return Eigen::Vector3d(path[k - 1] + u * (path[k] - path[k - 1]));
  };
  pb.q0.resize(3, pieces - 1);
  for (int i = 1; i < pieces; ++i) pb.q0.col(i - 1) = pointAt(length * i / pieces);
  pb.T0.resize(pieces);
  const double speed = params_.cruise_speed;
  for (int i = 0; i < pieces; ++i) pb.T0[i] = std::max(0.2, length / pieces / speed);
  // Starting slow costs time: lengthen the first piece a little.
  pb.T0[0] += 0.5 * std::max(0.0, speed - in.start_state.col(1).norm()) / speed * pb.T0[0];

  // Every plan ends at rest at its (local) target: what another agent predicts past its end, and
  // what this one flies should no newer plan come, is then the same standstill.
  pb.cost.head = in.start_state;
  pb.cost.tail.setZero();
  pb.cost.tail.col(0) = target;
  return path_status;
}

PlanStatus Planner::validate(const Trajectory& traj, const Problem& pb,
                             PlanDiagnostics& diag) const {
  if (traj.check() != TrajectoryCheck::kOk) return PlanStatus::kNonFinite;
  const double dt = params_.validation_dt;
  const int steps = std::max(1, static_cast<int>(std::ceil(traj.duration() / dt)));
  const DistanceField* field = pb.cost.field;
  const double agent_gap = 2.0 * params_.agent_radius;
  const double reach = agent_gap + 1.0;
  // A trajectory that starts inside a clearance (another agent or an earlier plan brought it
  // there) passes when it never gets closer than it starts: the way out of a contact must be a
  // valid plan, or two agents that touched would stop against each other for good.
  const Eigen::Vector3d p0 = traj.position(0.0);
  const double obstacle_needed =
      field != nullptr ? std::min(params_.agent_radius, field->distance(p0, nullptr) - kStartSlack)
                       : 0.0;
  std::vector<std::pair<int, double>>& needed = validation_needed_;  // slot -> gap needed
  needed.clear();
  pb.cost.swarm->forEachNear(
      pb.cost.t0, p0, reach,
      [&](int slot, const Eigen::Vector3d& q, const Eigen::Vector3d&, double margin) {
        const double gap0 = (p0 - q).norm() - margin;
        if (gap0 < agent_gap + kStartSlack) needed.emplace_back(slot, gap0 - kStartSlack);
      },
      /*include_far=*/true);
  auto neededFor = [&](int slot) {
    for (const auto& [s, gap] : needed) {
      if (s == slot) return gap;
    }
    return agent_gap;
  };
  double max_speed = 0.0, max_acc = 0.0;
  double min_obstacle = field != nullptr ? 1e9 : 1e3;
  double min_agent = 1e3;
  bool obstacle_hit = false;
  bool agent_hit = false;
  for (int k = 0; k <= steps; ++k) {
    const double t = traj.duration() * k / steps;
    const Eigen::Vector3d p = traj.position(t);
    max_speed = std::max(max_speed, traj.velocity(t).norm());
    max_acc = std::max(max_acc, traj.acceleration(t).norm());
    if (field != nullptr) {
      const double d = field->distance(p, nullptr);
      min_obstacle = std::min(min_obstacle, d);
      obstacle_hit = obstacle_hit || d < obstacle_needed;
    }
    // The gap to each neighbour beyond what it is owed (a stale one's margin on top).
    pb.cost.swarm->forEachNear(
        pb.cost.t0 + t, p, reach,
        [&](int slot, const Eigen::Vector3d& q, const Eigen::Vector3d&, double margin) {
          const double gap = (p - q).norm() - margin;
          min_agent = std::min(min_agent, gap);
          agent_hit = agent_hit || (gap < agent_gap && gap < neededFor(slot));
        },
        /*include_far=*/true);
  }
  diag.max_speed = max_speed;
  diag.min_obstacle_distance = min_obstacle;
  diag.min_agent_distance = min_agent;
  const double tol = 1.0 + params_.limit_tolerance;
  if (max_speed > params_.max_vel * tol || max_acc > params_.max_acc * tol)
    return PlanStatus::kLimitsViolated;
  if (obstacle_hit) return PlanStatus::kObstacleCollision;
  if (agent_hit) return PlanStatus::kAgentCollision;
  return PlanStatus::kOk;
}

PlanResult Planner::plan(const PlannerInput& in) {
  if (!checkInput(in)) return PlanResult{};
  const Eigen::Vector3d p0 = in.start_state.col(0);
  if ((in.goal - p0).norm() < params_.goal_tolerance_m && in.start_state.col(1).norm() < 0.2) {
    return hold(in);
  }
  // A detouring agent leaves the formation out: the formation may be what holds it back.
  const bool with_formation = params_.formation_enabled && !in.detour;
  PlanResult result = optimize(in, with_formation);
  if (isUsable(result.status) || result.status == PlanStatus::kInvalidInput) return result;
  const PlanStatus first_failure = result.status;
  const PlanDiagnostics first = result.diagnostics;
  if (with_formation) {
    PlanResult safe = optimize(in, false);
    safe.ofps = std::move(result.ofps);
    safe.diagnostics.attempts += first.attempts;
    safe.diagnostics.ofps_ms += first.ofps_ms;
    safe.diagnostics.optimize_ms += first.optimize_ms;
    safe.diagnostics.ofps_valid_stamps = first.ofps_valid_stamps;
    safe.diagnostics.ofps_mean_inliers = first.ofps_mean_inliers;
    safe.diagnostics.laplacian_ms += first.laplacian_ms;
    safe.diagnostics.laplacian_stamps = first.laplacian_stamps;
    safe.diagnostics.laplacian_mean_agents = first.laplacian_mean_agents;
    safe.diagnostics.laplacian_mean_rejected = first.laplacian_mean_rejected;
    safe.diagnostics.first_failure = first_failure;
    if (isUsable(safe.status)) {
      safe.status = PlanStatus::kWithoutFormation;
      return safe;
    }
    result = std::move(safe);
  }
  const double t0 = now();
  Problem pb;
  pb.cost.t0 = in.start_time;
  pb.cost.field = in.field;
  pb.cost.swarm = &swarm_;
  result.diagnostics.first_failure = first_failure;
  // The rest of what the agent flies, if it still passes: the others already expect it.
  if (in.committed != nullptr) {
    Trajectory rest = in.committed->remainderFrom(in.start_time);
    if (!rest.empty() && validate(rest, pb, result.diagnostics) == PlanStatus::kOk) {
      result.trajectory = std::move(rest);
      result.status = PlanStatus::kContinuing;
      result.diagnostics.optimize_ms += 1e3 * (now() - t0);
      return result;
    }
  }
  // No plan passed: stop, and say so. The plain stop, else an evasive one (to either side, up,
  // down, back) that passes; else the one that keeps the most room. It is flown whatever the
  // check says: it is what the agent does, and the others avoid what it broadcasts.
  StopLimits limits;
  limits.max_acc = params_.max_acc;
  limits.max_jerk = params_.max_jerk;
  const Eigen::Vector3d v = in.start_state.col(1);
  const Eigen::Vector3d ahead =
      v.norm() > 0.1 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
  Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(ahead);
  side = side.norm() > 1e-6 ? Eigen::Vector3d(side.normalized()) : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d offsets[] = {Eigen::Vector3d::Zero(), kEvasion * side, -kEvasion * side,
                                     kEvasion * up,           -kEvasion * up,  -kEvasion * ahead};
  double best_room = -1e300;
  for (const Eigen::Vector3d& offset : offsets) {
    PlanDiagnostics d = result.diagnostics;
    Trajectory stop =
        stoppingTrajectory(in.start_state, in.start_time, limits, params_.hold_duration_s, offset);
    const PlanStatus check = validate(stop, pb, d);
    const double room = std::min(d.min_agent_distance - 2.0 * params_.agent_radius,
                                 d.min_obstacle_distance - params_.agent_radius);
    if (check == PlanStatus::kOk || room > best_room) {
      best_room = room;
      result.trajectory = std::move(stop);
      result.diagnostics = d;
      result.diagnostics.stop_check = check;
    }
    if (check == PlanStatus::kOk) break;
  }
  result.diagnostics.optimize_ms += 1e3 * (now() - t0);
  result.status = PlanStatus::kStopping;
  return result;
}

PlanResult Planner::optimize(const PlannerInput& in, bool with_formation) {
  const double t_begin = now();
  PlanResult result;
  PlanDiagnostics& diag = result.diagnostics;
  Problem pb;
  PlanCostSetup& c = pb.cost;
  c.t0 = in.start_time;
  c.field = in.field;

  // 1. OFPS over the formation stamps (paper Eq. 7-10), own agent excluded; or a baseline's
  //    Laplacian term over the same stamps.
  const bool ofps = params_.formation_method == FormationMethod::kOfps;
  if (with_formation && in.desired_formation != nullptr) {
    std::vector<double> stamps(params_.formation_stamps + 1);
    for (int m = 0; m <= params_.formation_stamps; ++m)
      stamps[m] = in.start_time + m * params_.formation_stamp_dt;
    if (ofps) {
      result.ofps = computeOfps(*in.desired_formation, in.self_slot, in.neighbors, stamps,
                                params_.prediction, params_.ofps, &ofps_state_);
      double inliers = 0.0;
      for (const OfpsStamp& s : result.ofps.stamps) {
        if (!s.valid) continue;
        c.targets.push_back({s.time, s.ofp});
        inliers += s.inliers;
      }
      diag.ofps_valid_stamps = static_cast<int>(c.targets.size());
      diag.ofps_mean_inliers = c.targets.empty() ? 0.0 : inliers / c.targets.size();
    } else {
      prepareLaplacian(in, stamps, c, diag);
    }
  }
  const double t_ofps = now();
  (ofps ? diag.ofps_ms : diag.laplacian_ms) = 1e3 * (t_ofps - t_begin);

  // 2. Initial guess: local target and (if blocked) an A* path.
  diag.path_status = initialGuess(in, pb);
  diag.detour = pb.detour;
  diag.pieces = c.pieces;

  // 3. Others' predicted motion over a generous window around the new trajectory.
  const double window = 1.5 * pb.T0.sum() + 1.0;  // the optimizer rarely stretches time beyond this
  swarm_.build(in.neighbors, in.start_time, in.start_time + window, params_.prediction);
  c.swarm = &swarm_;
  diag.neighbors_usable = swarm_.usableCount();
  diag.neighbors_stale = swarm_.staleCount();

  c.integral.samples_per_piece = params_.samples_per_piece;
  c.integral.obstacle_weight = params_.w_obstacle;
  c.integral.obstacle_clearance = params_.obstacle_clearance;
  c.integral.swarm_weight = params_.w_swarm;
  c.integral.swarm_clearance = params_.swarm_clearance;
  c.integral.swarm_z_scale = params_.swarm_z_scale;
  c.integral.feasibility_weight = params_.w_feasibility;
  c.integral.max_vel = params_.max_vel;
  c.integral.max_acc = params_.max_acc;
  c.integral.max_jerk = params_.max_jerk;
  c.w_formation = with_formation ? params_.w_formation : 0.0;
  c.formation_huber_m = params_.formation_huber_m;
  c.w_effort = params_.w_effort;
  c.w_time = params_.w_time;

  // 4. L-BFGS over x = [q (3(M-1)), tau (M)]; a failed fine check retries once with the
  //    violated term weighted up.
  cost_.reset(c);
  Eigen::VectorXd x = PlanCost::variables(pb.q0, pb.T0);
  // Only neighbours that come near the initial guess take part in the swarm term.
  Eigen::VectorXd g(x.size());
  cost_.evaluate(x, g);
  const double cull_radius = params_.swarm_clearance * params_.swarm_z_scale + kGuessDeviation;
  swarm_.keepNear(cost_.trajectory(), cull_radius);
  PlanCostSetup& weights = cost_.setup();

  PlanStatus status = PlanStatus::kOptimizerFailed;
  for (int attempt = 0; attempt < 2; ++attempt) {
    ++diag.attempts;
    const LbfgsResult opt = lbfgsMinimize(
        x, [&](const Eigen::VectorXd& xx, Eigen::VectorXd& gg) { return cost_.evaluate(xx, gg); },
        params_.lbfgs);
    diag.lbfgs_status = opt.status;
    diag.iterations += opt.iterations;
    diag.evaluations += opt.evaluations;
    diag.cost = opt.cost;
    if (!isUsable(opt.status)) {
      status = PlanStatus::kOptimizerFailed;
      break;
    }
    diag.cost = cost_.evaluate(x, g);  // at the final point: MINCO then holds x's trajectory
    diag.penalties = cost_.lastPenalties();
    diag.formation_cost = cost_.lastFormation();
    result.trajectory = cost_.trajectory();
    status = validate(result.trajectory, pb, diag);
    if (status == PlanStatus::kObstacleCollision) {
      weights.integral.obstacle_weight *= 4.0;
      weights.integral.samples_per_piece *= 3;
    } else if (status == PlanStatus::kAgentCollision) {
      // Usually a close pass that fell between two samples of a stretched piece: sample densely,
      // and consider the neighbours near the failed trajectory too.
      weights.integral.swarm_weight *= 4.0;
      weights.integral.samples_per_piece *= 3;
      swarm_.keepNear(result.trajectory, cull_radius);
    } else if (status == PlanStatus::kLimitsViolated) {
      weights.integral.feasibility_weight *= 10.0;
    } else {
      break;
    }
  }
  result.status = status;
  diag.optimize_ms = 1e3 * (now() - t_ofps);
  return result;
}

}  // namespace flip::planning
