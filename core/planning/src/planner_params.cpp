// The name table behind setPlannerParam / getPlannerParam.
#include "flip/planning/planner_params.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <utility>

namespace flip::planning {

namespace {

struct Entry {
  const char* name;
  std::function<double&(PlannerParams&)> ref;  // doubles
  std::function<int&(PlannerParams&)> iref;    // integers
  std::function<bool&(PlannerParams&)> bref;   // booleans
};

// clang-format off
#define FLIP_D(field) \
  Entry { #field, [](PlannerParams& p) -> double& { return p.field; }, nullptr, nullptr }
#define FLIP_I(field) \
  Entry { #field, nullptr, [](PlannerParams& p) -> int& { return p.field; }, nullptr }
#define FLIP_B(field) \
  Entry { #field, nullptr, nullptr, [](PlannerParams& p) -> bool& { return p.field; } }
// clang-format on

const std::vector<Entry>& table() {
  static const std::vector<Entry> entries = {
      FLIP_D(max_vel),
      FLIP_D(max_acc),
      FLIP_D(max_jerk),
      FLIP_D(cruise_speed),
      FLIP_D(horizon_m),
      FLIP_D(piece_length_m),
      FLIP_I(max_pieces),
      FLIP_I(samples_per_piece),
      FLIP_D(w_formation),
      FLIP_D(w_effort),
      FLIP_D(w_time),
      FLIP_D(w_obstacle),
      FLIP_D(w_swarm),
      FLIP_D(w_feasibility),
      FLIP_D(formation_huber_m),
      FLIP_D(obstacle_clearance),
      FLIP_D(swarm_clearance),
      FLIP_D(swarm_z_scale),
      FLIP_D(agent_radius),
      FLIP_B(formation_enabled),
      FLIP_I(formation_stamps),
      FLIP_D(formation_stamp_dt),
      FLIP_D(validation_dt),
      FLIP_D(limit_tolerance),
      FLIP_D(goal_tolerance_m),
      FLIP_D(hold_duration_s),
      FLIP_D(replan_period_s),
      FLIP_D(replan_lead_s),
      FLIP_I(repeat_count),
      FLIP_D(repeat_interval_s),
      FLIP_D(repeat_deviation_m),
      FLIP_D(conflict_horizon_s),
      Entry{"ransac_threshold",
            [](PlannerParams& p) -> double& { return p.ofps.ransac.inlier_threshold_m; }, nullptr,
            nullptr},
      Entry{"ransac_confidence",
            [](PlannerParams& p) -> double& { return p.ofps.ransac.confidence; }, nullptr, nullptr},
      Entry{"ransac_max_iterations", nullptr,
            [](PlannerParams& p) -> int& { return p.ofps.ransac.max_iterations; }, nullptr},
      Entry{"prediction_max_age_s",
            [](PlannerParams& p) -> double& { return p.prediction.max_age_s; }, nullptr, nullptr},
      Entry{"prediction_stale_margin_after_s",
            [](PlannerParams& p) -> double& { return p.prediction.stale_margin_after_s; }, nullptr,
            nullptr},
      Entry{"prediction_stale_margin_rate_mps",
            [](PlannerParams& p) -> double& { return p.prediction.stale_margin_rate_mps; }, nullptr,
            nullptr},
      Entry{"prediction_stale_margin_max_m",
            [](PlannerParams& p) -> double& { return p.prediction.stale_margin_max_m; }, nullptr,
            nullptr},
      Entry{"lbfgs_max_iterations", nullptr,
            [](PlannerParams& p) -> int& { return p.lbfgs.max_iterations; }, nullptr},
      Entry{"laplacian_weight", [](PlannerParams& p) -> double& { return p.laplacian.weight; },
            nullptr, nullptr},
      Entry{"laplacian_edge_fraction",
            [](PlannerParams& p) -> double& { return p.laplacian.edge_fraction; }, nullptr,
            nullptr},
      Entry{"laplacian_clique_tolerance_m",
            [](PlannerParams& p) -> double& { return p.laplacian.consistency.tolerance_m; },
            nullptr, nullptr},
  };
  return entries;
}

#undef FLIP_D
#undef FLIP_I
#undef FLIP_B

const Entry* find(const std::string& name) {
  for (const Entry& e : table()) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

}  // namespace

const std::vector<std::string>& plannerParamNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Entry& e : table()) out.emplace_back(e.name);
    return out;
  }();
  return names;
}

Status setPlannerParam(PlannerParams& params, const std::string& name, double value) {
  const Entry* e = find(name);
  if (e == nullptr) return Error{"planner." + name + ": unknown planner parameter"};
  if (!std::isfinite(value)) return Error{"planner." + name + ": must be a finite number"};
  if (e->ref) {
    e->ref(params) = value;
  } else if (e->iref) {
    if (std::abs(value - std::round(value)) > 1e-9 || std::abs(value) > 1e9) {
      return Error{"planner." + name + ": must be a whole number, got " + std::to_string(value)};
    }
    e->iref(params) = static_cast<int>(std::lround(value));
  } else {
    if (value != 0.0 && value != 1.0)
      return Error{"planner." + name + ": must be 0 or 1 (or false/true)"};
    e->bref(params) = value != 0.0;
  }
  return Status::success();
}

double getPlannerParam(const PlannerParams& params, const std::string& name) {
  const Entry* e = find(name);
  if (e == nullptr) return std::numeric_limits<double>::quiet_NaN();
  PlannerParams copy = params;
  if (e->ref) return e->ref(copy);
  if (e->iref) return e->iref(copy);
  return e->bref(copy) ? 1.0 : 0.0;
}

}  // namespace flip::planning
