// The in-process FLIP check: agents plan in turn every replanning period on a synthetic clock.
#include "flip/harness/harness.hpp"

#include "flip/agent/fault_state.hpp"
#include "flip/agent/motion.hpp"

#include "flip/planning/metrics.hpp"
#include "flip/world/collision.hpp"
#include "flip/world/esdf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace flip::harness {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

world::ForestParams HarnessConfig::defaultForest() {
  world::ForestParams f;
  f.region = world::Aabb{Eigen::Vector3d(-8.0, -7.0, 0.0), Eigen::Vector3d(8.0, 7.0, 6.0)};
  f.cylinder_count = 30;
  f.radius_min_m = 0.2;
  f.radius_max_m = 0.4;
  f.floor_to_ceiling = true;
  f.min_center_distance_m = 2.0;
  f.resolution_m = 0.1;
  f.seed = 7;
  return f;
}

std::string HarnessReport::toJson() const {
  std::ostringstream os;
  os.precision(6);
  os << "{\"agents\":" << agents << ",\"normal_agents\":" << normal_agents
     << ",\"reached_goal\":" << reached_goal
     << ",\"obstacle_collision_samples\":" << obstacle_collision_samples
     << ",\"agent_collision_samples\":" << agent_collision_samples
     << ",\"abnormal_pair_collision_samples\":" << abnormal_pair_collision_samples
     << ",\"min_agent_distance_m\":" << min_agent_distance_m
     << ",\"min_obstacle_clearance_m\":" << min_obstacle_clearance_m
     << ",\"e_dist_mean\":" << e_dist_mean << ",\"e_dist_normal_mean\":" << e_dist_normal_mean
     << ",\"e_dist_normal_final\":" << e_dist_normal_final
     << ",\"e_dist_normal_max\":" << e_dist_normal_max << ",\"plan_ms_mean\":" << plan_ms_mean
     << ",\"plan_ms_max\":" << plan_ms_max << ",\"plans\":" << plans
     << ",\"plan_failures\":" << plan_failures << ",\"sim_time_s\":" << sim_time_s
     << ",\"forest\":\"" << forest_status << "\",\"obstacles\":" << obstacles << "}";
  return os.str();
}

HarnessReport runHarness(const HarnessConfig& cfg) {
  HarnessReport report;
  auto desired_or = planning::makeFormation(cfg.formation);
  if (!desired_or.ok()) {
    report.forest_status = desired_or.error().message;
    return report;
  }
  const Eigen::Matrix3Xd desired = *desired_or;
  const int n = static_cast<int>(desired.cols());
  report.agents = n;

  // The map: a seeded forest with the start and goal areas kept free, its ESDF and FCL world.
  world::ForestParams forest_params = cfg.forest;
  const Eigen::Vector3d half =
      desired.rowwise().maxCoeff().cwiseMax(-desired.rowwise().minCoeff()) +
      Eigen::Vector3d::Constant(1.0);
  forest_params.keep_out.push_back({cfg.start_centre - half, cfg.start_centre + half});
  forest_params.keep_out.push_back({cfg.goal_centre - half, cfg.goal_centre + half});
  const world::Forest forest = world::generateForest(forest_params);
  report.forest_status = world::toString(forest.status);
  report.obstacles =
      static_cast<int>(forest.obstacles.cylinders.size() + forest.obstacles.rings.size());
  if (forest.tree == nullptr) return report;
  world::EsdfParams esdf_params;
  const Eigen::Vector3d lo =
      cfg.start_centre.cwiseMin(cfg.goal_centre) - half - Eigen::Vector3d(6, 6, 0);
  const Eigen::Vector3d hi =
      cfg.start_centre.cwiseMax(cfg.goal_centre) + half + Eigen::Vector3d(6, 6, 0);
  esdf_params.bounds =
      world::Aabb{Eigen::Vector3d(std::floor(lo.x()), std::floor(lo.y()), 0.0),
                  Eigen::Vector3d(std::ceil(hi.x()), std::ceil(hi.y()), cfg.ceiling_m)};
  esdf_params.resolution_m = cfg.esdf_resolution_m;
  esdf_params.ceiling_enabled = true;
  esdf_params.ceiling_z_m = cfg.ceiling_m;
  const world::EsdfBuild esdf = world::EsdfMap::build(*forest.tree, esdf_params);
  if (esdf.map == nullptr) {
    report.forest_status = world::toString(esdf.status);
    return report;
  }
  const world::CollisionWorld collisions(forest.tree);

  // Agents start in formation; agent i's goal is its slot at the goal centre.
  std::vector<planning::Trajectory> traj(n);
  std::vector<Eigen::Vector3d> goals(n);
  std::vector<bool> normal(n, true);
  std::vector<planning::Planner> planners;
  planners.reserve(n);
  for (int i = 0; i < n; ++i) {
    goals[i] = cfg.goal_centre + desired.col(i);
    traj[i] =
        agent::hoverTrajectory(cfg.start_centre + desired.col(i), 0.0, 3.0 * cfg.replan_period_s);
    planners.emplace_back(cfg.planner, &steadySeconds);
  }
  std::vector<agent::FaultState> fault_states(n);
  std::vector<bool> fault_started(n, false);
  for (const Fault& f : cfg.faults) {
    if (f.agent >= 0 && f.agent < n) normal[f.agent] = false;
  }
  report.plan_failures_per_agent.assign(n, 0);
  report.last_failure.assign(n, "");
  report.normal_agents = static_cast<int>(std::count(normal.begin(), normal.end(), true));
  std::vector<int> normal_ids;
  for (int i = 0; i < n; ++i) {
    if (normal[i]) normal_ids.push_back(i);
  }

  planning::FormationErrorAverage e_all, e_normal;
  double plan_ms_sum = 0.0;
  report.min_agent_distance_m = std::numeric_limits<double>::infinity();
  report.min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  world::SwarmCheckParams check;
  check.agent_radius_m = cfg.collision_radius_m;
  Eigen::Matrix3Xd positions(3, n);
  std::vector<Eigen::Vector3d> position_list(n);

  double t = 0.0;
  bool done = false;
  while (!done && t < cfg.max_sim_time_s) {
    // An abnormal agent stops planning and broadcasts its faulty motion, republished every period
    // like any agent's trajectory (so it never goes stale for the others).
    for (const Fault& f : cfg.faults) {
      if (t < f.at_s || f.agent < 0 || f.agent >= n) continue;
      const Eigen::Matrix3d state = traj[f.agent].stateAt(t - traj[f.agent].startTime());
      if (!fault_started[f.agent]) {
        fault_started[f.agent] = true;
        fault_states[f.agent].assign(f.fault, f.at_s, state.col(0));
      }
      if (auto motion = fault_states[f.agent].motion(state, t, 10.0)) {
        traj[f.agent] = std::move(*motion);
      }
    }
    // Each normal agent plans in turn from its committed state, seeing the others' latest plans.
    for (int i = 0; i < n; ++i) {
      const bool faulted = std::any_of(cfg.faults.begin(), cfg.faults.end(),
                                       [&](const Fault& f) { return f.agent == i && t >= f.at_s; });
      if (faulted) continue;
      planning::PlannerInput in;
      in.start_time = t;
      in.start_state = traj[i].stateAt(t - traj[i].startTime());
      in.goal = goals[i];
      in.desired_formation = &desired;
      in.self_slot = i;
      in.field = esdf.map.get();
      for (int j = 0; j < n; ++j) {
        if (j != i) in.neighbors.push_back({j, &traj[j]});
      }
      const double t_begin = steadySeconds();
      planning::PlanResult r = planners[i].plan(in);
      const double ms = 1e3 * (steadySeconds() - t_begin);
      plan_ms_sum += ms;
      report.plan_ms_max = std::max(report.plan_ms_max, ms);
      ++report.plans;
      if (planning::isUsable(r.status)) {
        traj[i] = std::move(r.trajectory);
      } else {
        ++report.plan_failures;  // keeps flying its last valid trajectory
        ++report.plan_failures_per_agent[i];
        report.last_failure[i] = std::string(planning::toString(r.status)) + "/" +
                                 planning::toString(r.diagnostics.lbfgs_status) + "/" +
                                 planning::toString(r.diagnostics.path_status);
      }
    }
    // Fly one period with perfect tracking; check collisions and formation error finely.
    const int steps = static_cast<int>(std::round(cfg.replan_period_s / cfg.check_dt_s));
    for (int s = 1; s <= steps; ++s) {
      const double tau = t + s * cfg.check_dt_s;
      for (int i = 0; i < n; ++i) {
        position_list[i] = traj[i].positionAt(tau);
        positions.col(i) = position_list[i];
      }
      const world::SwarmCheck c = collisions.checkSwarm(position_list, check);
      report.obstacle_collision_samples += static_cast<int>(c.obstacle_collisions.size());
      for (const world::AgentPair& pair : c.colliding_pairs) {
        if (normal[pair.first] || normal[pair.second]) {
          ++report.agent_collision_samples;
        } else {
          ++report.abnormal_pair_collision_samples;
        }
      }
      report.min_agent_distance_m =
          std::min(report.min_agent_distance_m, c.closest_pair.distance_m);
      report.min_obstacle_clearance_m =
          std::min(report.min_obstacle_clearance_m, c.min_obstacle_clearance_m);
      e_all.add(planning::formationError(positions, desired));
      const planning::FormationError en =
          planning::formationErrorSubset(positions, desired, normal_ids);
      e_normal.add(en);
      if (planning::hasValue(en.status)) {
        report.e_dist_normal_final = en.value;
        report.e_dist_normal_max = std::max(report.e_dist_normal_max, en.value);
      }
    }
    t += cfg.replan_period_s;
    report.e_dist_normal_series.push_back(report.e_dist_normal_final);
    int reached = 0;
    for (int i : normal_ids)
      reached += (traj[i].positionAt(t) - goals[i]).norm() < cfg.goal_tolerance_m;
    report.reached_goal = reached;
    done = reached == report.normal_agents;
  }
  report.sim_time_s = t;
  for (int i = 0; i < n; ++i)
    report.goal_distance_m.push_back((traj[i].positionAt(t) - goals[i]).norm());
  report.e_dist_mean = e_all.mean();
  report.e_dist_normal_mean = e_normal.mean();
  report.plan_ms_mean = report.plans > 0 ? plan_ms_sum / report.plans : 0.0;
  return report;
}

}  // namespace flip::harness
