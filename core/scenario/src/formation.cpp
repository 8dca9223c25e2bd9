// Scenario formation -> planning::makeFormation.
#include "flip/scenario/formation.hpp"

#include "flip/planning/formations.hpp"

namespace flip::scenario {

Result<Eigen::Matrix3Xd> desiredFormation(const FormationSpec& formation, int count) {
  const auto shape = planning::shapeFromName(toString(formation.shape));
  if (!shape) return Error{"agents.formation.shape: " + shape.error().message};
  planning::FormationSpec spec;
  spec.shape = *shape;
  spec.agents = count;
  spec.spacing_m = formation.spacing_m;
  spec.seed = formation.seed;
  const int points = static_cast<int>(formation.points.size());
  spec.points.resize(3, points);
  for (int i = 0; i < points; ++i)
    spec.points.col(i) = formation.points[static_cast<std::size_t>(i)];
  return planning::makeFormation(spec);
}

Eigen::Vector3d startPosition(const AgentsSpec& agents, const Eigen::Matrix3Xd& desired,
                              int agent) {
  return agents.start_center + desired.col(agent);
}

Eigen::Vector3d goalPosition(const Eigen::Vector3d& goal_center, const Eigen::Matrix3Xd& desired,
                             int agent) {
  return goal_center + desired.col(agent);
}

}  // namespace flip::scenario
