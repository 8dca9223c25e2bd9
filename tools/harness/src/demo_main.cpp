// flip_demo: runs the in-process FLIP check and prints its report as one JSON line.
// Usage: flip_demo [--agents N] [--faults K] [--seed S] [--obstacles K] [--obstacle-spacing M]
// [--method flip|laplacian|laplacian_sparse|laplacian_clique] [--set planner_param=value ...]
#include "flip/harness/harness.hpp"
#include "flip/planning/planner_params.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  flip::harness::HarnessConfig cfg;
  int faults = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "flip_demo: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--agents") {
      cfg.formation.agents = std::atoi(next());
    } else if (arg == "--faults") {
      faults = std::atoi(next());
    } else if (arg == "--seed") {
      cfg.forest.seed = std::strtoull(next(), nullptr, 10);
    } else if (arg == "--obstacles") {
      cfg.forest.cylinder_count = std::atoi(next());
    } else if (arg == "--obstacle-spacing") {
      cfg.forest.min_center_distance_m = std::strtod(next(), nullptr);
    } else if (arg == "--method") {
      const std::string name = next();
      const auto method = flip::planning::formationMethodFromString(name);
      if (!method) {
        std::fprintf(stderr,
                     "flip_demo: --method: expected flip, laplacian, laplacian_sparse or "
                     "laplacian_clique, got '%s'\n",
                     name.c_str());
        return 2;
      }
      cfg.planner.formation_method = *method;
    } else if (arg == "--set") {
      const std::string kv = next();
      const auto eq = kv.find('=');
      const flip::Status st =
          eq == std::string::npos
              ? flip::Status(flip::Error{"--set " + kv + ": expected name=value"})
              : flip::planning::setPlannerParam(cfg.planner, kv.substr(0, eq),
                                                std::strtod(kv.c_str() + eq + 1, nullptr));
      if (!st.ok()) {
        std::fprintf(stderr, "flip_demo: %s\n", st.error().message.c_str());
        return 2;
      }
    } else if (arg == "--help" || arg == "-h") {
      std::printf(
          "usage: flip_demo [--agents N] [--faults K] [--seed S] [--obstacles K] "
          "[--obstacle-spacing M] [--method flip|laplacian|laplacian_sparse|laplacian_clique] "
          "[--set planner_param=value ...]\n");
      return 0;
    } else {
      std::fprintf(stderr, "flip_demo: unknown argument '%s'\n", arg.c_str());
      return 2;
    }
  }
  for (int k = 0; k < faults; ++k) {
    flip::harness::Fault f;
    f.agent = (k * 7 + 3) % cfg.formation.agents;
    f.at_s = 4.0;
    if (k % 2 != 0) {
      f.fault.kind = flip::protocol::FaultKind::kDrift;
      f.fault.drift_velocity_mps = Eigen::Vector3d(0.0, 0.6, 0.0);
    }
    cfg.faults.push_back(f);
  }
  const flip::harness::HarnessReport r = flip::harness::runHarness(cfg);
  std::cout << r.toJson() << std::endl;
  if (std::getenv("FLIP_DEMO_VERBOSE") != nullptr) {
    std::cerr << "e_dist (normal) per period:";
    for (double e : r.e_dist_normal_series) std::cerr << ' ' << e;
    std::cerr << "\ngoal distance per agent:";
    for (double d : r.goal_distance_m) std::cerr << ' ' << d;
    std::cerr << "\nfailures per agent:";
    for (size_t i = 0; i < r.plan_failures_per_agent.size(); ++i) {
      if (r.plan_failures_per_agent[i] > 0)
        std::cerr << ' ' << i << ':' << r.plan_failures_per_agent[i] << '(' << r.last_failure[i]
                  << ')';
    }
    std::cerr << '\n';
  }
  return r.reached_goal == r.normal_agents && r.obstacle_collision_samples == 0 &&
                 r.agent_collision_samples == 0
             ? 0
             : 1;
}
