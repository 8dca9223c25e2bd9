// The planner parameters of a run, as every process derives them from the scenario: the defaults,
// the agents' collision radius, then the `planner` section's overrides, validated.
#pragma once

#include "flip/common/result.hpp"
#include "flip/planning/planner.hpp"
#include "flip/scenario/scenario.hpp"

namespace flip::scenario {

// The formation method follows planner.method; agent_radius is at least agents.radius_m; each
// override goes through planning::setPlannerParam.
// Errors name the key ("planner.w_swarm: ..."). Per-agent settings (the RANSAC seed) are the
// agent's.
Result<planning::PlannerParams> plannerParamsFor(const Scenario& scenario);

}  // namespace flip::scenario
