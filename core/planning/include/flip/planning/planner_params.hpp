// Named access to the planner parameters, so scenario files and command lines can override them
// ("max_vel", "w_formation", ...). One table of names serves setting, listing and documentation.
#pragma once

#include "flip/planning/planner.hpp"

#include "flip/common/result.hpp"

#include <string>
#include <vector>

namespace flip::planning {

// Every name setPlannerParam() accepts, in a stable order.
const std::vector<std::string>& plannerParamNames();

// Sets one parameter by name (integers are rounded and must be whole numbers; booleans take 0/1).
// Unknown names and non-finite values are errors naming the parameter. Ranges are checked by
// validateParams() once all overrides are applied.
Status setPlannerParam(PlannerParams& params, const std::string& name, double value);

// The current value of a named parameter (NaN for an unknown name).
double getPlannerParam(const PlannerParams& params, const std::string& name);

}  // namespace flip::planning
