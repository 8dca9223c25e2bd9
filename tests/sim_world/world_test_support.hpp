// Helpers of the world-process tests: small scenarios, simple trajectories, seeded random ones.
#pragma once

#include "flip/planning/trajectory.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/scenario/scenario.hpp"

#include <Eigen/Core>

#include <random>

namespace flip::sim_world::testing {

// Two agents (cube, 1.8 m apart), an empty map, 50 Hz, 10 s.
inline scenario::Scenario smallScenario(int agents = 2) {
  scenario::Scenario s;
  s.name = "world_test";
  s.seed = 7;
  s.duration_s = 10.0;
  s.agents.count = agents;
  s.agents.start_center = Eigen::Vector3d(0.0, 0.0, 2.0);
  s.agents.goal_center = Eigen::Vector3d(10.0, 0.0, 2.0);
  s.world.map.kind = scenario::MapKind::kEmpty;
  return s;
}

// Holds `p` from `start` for `duration` seconds.
inline planning::Trajectory hover(const Eigen::Vector3d& p, double start, double duration) {
  planning::Coefficients c = planning::Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  return planning::Trajectory(start, Eigen::VectorXd::Constant(1, duration), c);
}

// Moves from `p` at constant velocity `v`.
inline planning::Trajectory line(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double start,
                                 double duration) {
  planning::Coefficients c = planning::Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  c.row(1) = v.transpose();
  return planning::Trajectory(start, Eigen::VectorXd::Constant(1, duration), c);
}

// `pieces` pieces of random quintics (durations 0.3-1.2 s, coefficients in [-1, 1] around p).
inline planning::Trajectory randomTrajectory(std::mt19937_64& rng, const Eigen::Vector3d& p,
                                             double start, int pieces) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd durations(pieces);
  planning::Coefficients c(6 * pieces, 3);
  for (int i = 0; i < pieces; ++i) {
    durations[i] = 0.75 + 0.45 * u(rng);
    for (int r = 0; r < 6; ++r) {
      for (int k = 0; k < 3; ++k) {
        c(6 * i + r, k) = (r == 0 ? p[k] : 0.0) + u(rng) * (r < 2 ? 1.0 : 0.1);
      }
    }
  }
  return planning::Trajectory(start, durations, c);
}

inline protocol::AgentTrajectory sample(uint32_t agent, uint32_t seq, double stamp,
                                        planning::Trajectory trajectory, uint8_t status = 0,
                                        uint32_t neighbours = 0) {
  protocol::AgentTrajectory t;
  t.agent_id = agent;
  t.seq = seq;
  t.stamp = stamp;
  t.trajectory = std::move(trajectory);
  t.planner.status = status;
  t.planner.neighbours = neighbours;
  return t;
}

}  // namespace flip::sim_world::testing
