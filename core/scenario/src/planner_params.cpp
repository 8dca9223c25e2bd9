// The scenario's planner section applied to the planner's defaults.
#include "flip/scenario/planner_params.hpp"

#include <algorithm>

#include "flip/planning/planner_params.hpp"

namespace flip::scenario {

namespace {

planning::FormationMethod formationMethodFor(PlannerMethod method) {
  switch (method) {
    case PlannerMethod::kFlip:
      return planning::FormationMethod::kOfps;
    case PlannerMethod::kLaplacian:
      return planning::FormationMethod::kLaplacian;
    case PlannerMethod::kLaplacianSparse:
      return planning::FormationMethod::kLaplacianSparse;
    case PlannerMethod::kLaplacianClique:
      return planning::FormationMethod::kLaplacianClique;
  }
  return planning::FormationMethod::kOfps;
}

}  // namespace

Result<planning::PlannerParams> plannerParamsFor(const Scenario& scenario) {
  planning::PlannerParams params;
  params.formation_method = formationMethodFor(scenario.planner.method);
  params.agent_radius = std::max(params.agent_radius, scenario.agents.radius_m);
  for (const auto& [name, value] : scenario.planner.overrides) {
    if (Status s = planning::setPlannerParam(params, name, value); !s) {
      return Error{"planner." + name + ": " + s.error().message};
    }
  }
  if (Status s = planning::validateParams(params); !s) {
    return s.error();
  }
  return params;
}

}  // namespace flip::scenario
