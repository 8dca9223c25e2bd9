// flip_bench plan: one FLIP planning cycle for one agent among N others flying a cube formation
// into a seeded forest (the others' trajectories are fresh constant-velocity broadcasts).
#include "bench_util.hpp"
#include "benchmarks.hpp"

#include "flip/planning/formations.hpp"
#include "flip/planning/planner.hpp"
#include "flip/world/esdf.hpp"
#include "flip/world/forest.hpp"

#include <chrono>
#include <cmath>
#include <vector>

namespace flip::bench {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int runPlanBench(int argc, char** argv) {
  Options opt(argc, argv, {"agents", "repeats", "seed"});
  const int others = static_cast<int>(opt.integer("agents", 100, 0, 999));
  const int repeats = static_cast<int>(opt.integer("repeats", 200, 1, 100000));
  const auto seed = static_cast<std::uint64_t>(opt.integer("seed", 1, 0, 1LL << 40));
  if (!opt.ok()) {
    std::fprintf(stderr, "flip_bench plan: %s\n", opt.error().c_str());
    return 2;
  }
  const int n = others + 1;
  planning::FormationSpec spec;
  spec.agents = n;
  spec.spacing_m = 1.5;
  const auto desired_or = planning::makeFormation(spec);
  if (!desired_or.ok()) {
    std::fprintf(stderr, "flip_bench plan: %s\n", desired_or.error().message.c_str());
    return 2;
  }
  const Eigen::Matrix3Xd& desired = *desired_or;
  const Eigen::Vector3d half = desired.cwiseAbs().rowwise().maxCoeff();
  const double z_mid = half.z() + 1.0;  // formation centre height: lowest agent 1 m up
  const Eigen::Vector3d centre(0.0, 0.0, z_mid);

  // A forest ahead of the formation (anchor density 0.12 per square metre), the formation itself
  // standing in a clearing.
  world::ForestParams forest;
  forest.region =
      world::Aabb{Eigen::Vector3d(-half.x() - 2.0, -half.y() - 8.0, 0.0),
                  Eigen::Vector3d(half.x() + 14.0, half.y() + 8.0, 2.0 * half.z() + 3.0)};
  const Eigen::Vector3d extent = forest.region.extent();
  forest.cylinder_density_per_m2 = 0.12;
  forest.floor_to_ceiling = true;
  forest.min_center_distance_m = 1.5;
  forest.radius_min_m = 0.2;
  forest.radius_max_m = 0.4;
  forest.seed = seed;
  forest.keep_out.push_back({centre - half - Eigen::Vector3d::Constant(0.8),
                             centre + half + Eigen::Vector3d::Constant(0.8)});
  const world::Forest map = world::generateForest(forest);
  world::EsdfParams esdf_params;
  esdf_params.bounds = world::Aabb{
      Eigen::Vector3d(std::floor(forest.region.min.x()) - 2.0,
                      std::floor(forest.region.min.y()) - 2.0, 0.0),
      Eigen::Vector3d(std::ceil(forest.region.max.x()) + 4.0,
                      std::ceil(forest.region.max.y()) + 2.0, std::ceil(forest.region.max.z()))};
  esdf_params.ceiling_enabled = true;
  esdf_params.ceiling_z_m = esdf_params.bounds.max.z();
  const world::EsdfBuild esdf = world::EsdfMap::build(*map.tree, esdf_params);
  if (esdf.map == nullptr) {
    std::fprintf(stderr, "flip_bench plan: ESDF: %s\n", world::toString(esdf.status));
    return 2;
  }
  (void)extent;

  // Everybody flies +x at 1 m/s; trajectories broadcast just now (t0).
  const double t0 = 10.0;
  const Eigen::Vector3d velocity(1.0, 0.0, 0.0);
  std::vector<planning::Trajectory> trajectories(n);
  for (int j = 0; j < n; ++j) {
    planning::Coefficients c = planning::Coefficients::Zero(6, 3);
    c.row(0) = (centre + desired.col(j)).transpose();
    c.row(1) = velocity.transpose();
    trajectories[j] = planning::Trajectory(t0, Eigen::VectorXd::Constant(1, 8.0), c);
  }

  Timings total, ofps, optimize;
  double iterations = 0.0, formation_err = 0.0, min_agent = 1e9, min_obstacle = 1e9;
  int ok = 0, formation_samples = 0;
  for (int r = 0; r < repeats; ++r) {
    const int self = r % n;
    planning::Planner planner(planning::PlannerParams{}, &steadySeconds);
    planning::PlannerInput in;
    in.start_time = t0;
    in.start_state.col(0) = centre + desired.col(self);
    in.start_state.col(1) = velocity;
    in.goal = in.start_state.col(0) + Eigen::Vector3d(30.0, 0.0, 0.0);
    in.desired_formation = &desired;
    in.self_slot = self;
    in.field = esdf.map.get();
    for (int j = 0; j < n; ++j) {
      if (j != self) in.neighbors.push_back({j, &trajectories[j]});
    }
    const auto begin = Timings::Clock::now();
    const planning::PlanResult result = planner.plan(in);
    total.add(Timings::Clock::now() - begin);
    ofps.add(std::chrono::duration_cast<Timings::Clock::duration>(
        std::chrono::duration<double, std::milli>(result.diagnostics.ofps_ms)));
    optimize.add(std::chrono::duration_cast<Timings::Clock::duration>(
        std::chrono::duration<double, std::milli>(result.diagnostics.optimize_ms)));
    iterations += result.diagnostics.iterations;
    if (planning::isUsable(result.status)) {
      ++ok;
      min_agent = std::min(min_agent, result.diagnostics.min_agent_distance);
      min_obstacle = std::min(min_obstacle, result.diagnostics.min_obstacle_distance);
      for (const planning::OfpsStamp& s : result.ofps.stamps) {
        if (!s.valid) continue;
        formation_err += (result.trajectory.positionAt(s.time) - s.ofp).norm();
        ++formation_samples;
      }
    }
  }
  JsonLine()
      .add("bench", std::string("plan"))
      .add("agents", others)
      .add("repeats", repeats)
      .add("obstacles", static_cast<int>(map.obstacles.cylinders.size()))
      .add("mean_ms", total.mean())
      .add("p50_ms", total.percentile(0.5))
      .add("max_ms", total.max())
      .add("std_ms", total.stddev())
      .add("ofps_mean_ms", ofps.mean())
      .add("optimize_mean_ms", optimize.mean())
      .add("iterations_mean", iterations / repeats)
      .add("ok_ratio", static_cast<double>(ok) / repeats)
      .add("mean_ofp_tracking_error_m",
           formation_samples > 0 ? formation_err / formation_samples : NAN)
      .add("min_agent_distance_m", min_agent)
      .add("min_obstacle_distance_m", min_obstacle)
      .print();
  return 0;
}

}  // namespace flip::bench
