// The FLIP local planner for one agent (paper Fig. 2 and section IV): OFPS from the other agents'
// trajectories via RANSAC Sim(3), then MINCO trajectory optimization by L-BFGS under formation,
// obstacle, swarm-avoidance, feasibility, effort and time penalties, then a fine validity check.
// PlannerParams::formation_method swaps the formation term for a Laplacian baseline; nothing else
// changes. Pure: time comes in as arguments; an optional clock function only measures the
// diagnostics.
#pragma once

#include "flip/planning/consistency_clique.hpp"
#include "flip/planning/distance_field.hpp"
#include "flip/planning/laplacian_formation.hpp"
#include "flip/planning/lbfgs.hpp"
#include "flip/planning/minco.hpp"
#include "flip/planning/ofps.hpp"
#include "flip/planning/path_search.hpp"
#include "flip/planning/penalties.hpp"
#include "flip/planning/plan_cost.hpp"
#include "flip/planning/prediction.hpp"
#include "flip/planning/stopping.hpp"
#include "flip/planning/swarm_predictor.hpp"
#include "flip/planning/trajectory.hpp"

#include "flip/common/result.hpp"

#include <Eigen/Core>

#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace flip::planning {

// Which formation term the optimizer minimises (docs/planner.md, "Baselines"). Everything else
// (obstacle, swarm, feasibility, effort, time, validation, fallbacks, path search) is the same.
enum class FormationMethod {
  kOfps,             // FLIP: squared distance to the OFPS targets (RANSAC Sim(3) registration)
  kLaplacian,        // Quan et al.: normalized-Laplacian distance over the complete graph
  kLaplacianSparse,  // the same over a fixed sparse graph (formation_graph.hpp)
  kLaplacianClique,  // the complete graph after a maximum-clique consistency test (RE-Formation)
};
const char* toString(FormationMethod method);
// Inverse of toString ("flip", "laplacian", "laplacian_sparse", "laplacian_clique").
std::optional<FormationMethod> formationMethodFromString(std::string_view name);

// Settings of the Laplacian baselines (unused by kOfps).
struct LaplacianParams {
  // mu_f on the dimensionless f (FLIP's w_formation is per m^2, so it does not carry over: on the
  // 20-agent cube f grows by about 0.004 per m^2 one agent strays). Chosen by flying smoke20 from
  // 1e3 to 1e6 (docs/planner.md, "Baselines"): below 1e5 the term is too soft to hold the shape,
  // above 5e5 the agents' responses to each other overshoot. f sees a stray relative to the
  // formation's size (it is scale-invariant): a formation twice as wide needs four times the
  // weight for the same pull per metre.
  double weight = 2e5;
  // laplacian_sparse: target fraction of the complete graph's edges (0, 1]; the rule's required
  // edges are kept even when they exceed it. 0.3: RE-Formation's recommended sparsity.
  double edge_fraction = 0.3;
  // laplacian_clique: the pairwise consistency test (tolerance_m and the exact-search bounds).
  ConsistencyParams consistency;
};

struct PlannerParams {
  // Dynamics limits (feasibility penalty thresholds; validation allows limit_tolerance on top).
  double max_vel = 1.5;       // m/s
  double max_acc = 6.0;       // m/s^2
  double max_jerk = 20.0;     // m/s^3
  double cruise_speed = 1.2;  // m/s: initial-guess speed (every plan ends at rest)
  // Horizon and discretisation.
  double horizon_m = 7.5;  // local target distance (Quan: 1.5 x sensing range of 5 m)
  double piece_length_m =
      1.5;  // initial-guess piece length; M = ceil(path / this) in [2, max_pieces]
  int max_pieces = 8;
  int samples_per_piece = 8;  // kappa, constraint samples per piece
  // Weights (paper Table I).
  double w_formation = 300.0;    // mu_f
  double w_effort = 80.0;        // mu_e, on the jerk energy
  double w_time = 80.0;          // mu_t, on the total duration
  double w_obstacle = 1e4;       // mu_c
  double w_swarm = 1e4;          // mu_s
  double w_feasibility = 100.0;  // mu_d
  // Formation loss is squared up to this distance from the OFP and linear beyond (0: squared
  // everywhere, as in the paper). Keeps a lagging agent's pull bounded (see docs/planner.md).
  double formation_huber_m = 1.0;
  // Clearances.
  double obstacle_clearance = 0.5;  // m: obstacle penalty active below this signed distance
  double swarm_clearance = 0.75;    // m: swarm penalty ellipsoid radius (horizontal)
  double swarm_z_scale = 2.0;       // vertical axis of the swarm ellipsoid = clearance * this
  double agent_radius = 0.2;        // m: collision radius used by the validity check
  // Formation: OFPS stamps t0 + m * dt, m = 0..stamps.
  bool formation_enabled = true;    // false: the agent ignores the formation (J_f = 0)
  int formation_stamps = 20;        // M_c
  double formation_stamp_dt = 0.2;  // s
  OfpsParams ofps;                  // RANSAC (Table I) and fallback settings
  FormationMethod formation_method = FormationMethod::kOfps;  // set from planner.method
  LaplacianParams laplacian;                                  // the baselines' settings
  PredictionRule prediction;  // how other agents' trajectories are extrapolated and expired
  // Optimizer.
  LbfgsParams lbfgs = defaultLbfgs();
  // Validation of the result (fine check every validation_dt seconds).
  double validation_dt = 0.02;    // s
  double limit_tolerance = 0.3;   // relative excess over max_vel/max_acc accepted
  double goal_tolerance_m = 0.3;  // closer than this to the goal and slow: hold position
  double hold_duration_s = 2.0;   // duration of a hold trajectory at the goal
  PathSearchParams path_search;
  // Runtime cycle (used by the agent process and the world's lockstep, not by plan() itself).
  double replan_period_s = 1.0;  // s of sim time between an agent's replans
  double replan_lead_s = 0.1;    // s: a plan made at t starts at t + lead (real-time mode)
  // Broadcast repeats (agent process): a plan that puts the agent more than repeat_deviation_m
  // from where its previous broadcast said it would be within conflict_horizon_s is sent
  // repeat_count more times, every repeat_interval_s of sim time. Best-effort samples are lost
  // in bursts, and a missed stop is a neighbour flying into the stopped agent.
  int repeat_count = 4;
  double repeat_interval_s = 0.1;
  double repeat_deviation_m = 0.3;
  // A received trajectory that comes within 2 agent_radius of what this agent flies within
  // conflict_horizon_s makes it replan at once rather than at its next instant (real-time mode;
  // 0 = never).
  double conflict_horizon_s = 3.0;

  static LbfgsParams defaultLbfgs() {
    LbfgsParams p;
    p.memory = 16;
    p.max_iterations = 200;
    p.g_epsilon = 1e-5;
    p.past = 3;
    p.delta = 1e-5;
    return p;
  }
};

// Lists every out-of-range parameter ("planner.max_vel: must be > 0, got -1").
Status validateParams(const PlannerParams& params);

struct PlannerInput {
  double start_time = 0.0;  // absolute sim time at which the new trajectory starts
  Eigen::Matrix3d start_state = Eigen::Matrix3d::Zero();  // columns p, v, a at start_time
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();         // own goal position (world, m)
  const Eigen::Matrix3Xd* desired_formation = nullptr;    // one column per slot (m); may be null
  int self_slot = -1;                                     // own column in desired_formation
  std::vector<Neighbor> neighbors;       // the other agents' last trajectories (not owned)
  const DistanceField* field = nullptr;  // obstacles; null = free space
  // What the agent flies now (may be null): when no new plan passes the check, the part of it from
  // start_time on is kept if it still passes (others already expect it), before any stop.
  const Trajectory* committed = nullptr;
  // The agent is stalled (no progress for a while, agent::ProgressMonitor): its guide path is
  // searched to the goal itself over a wider box, and the formation is left out until it moves.
  bool detour = false;
};

// The outcome of a cycle. The values are wire codes (PlannerStats::status, Trajectory.plan_status,
// named in Trajectory.msg): never renumber, new ones go last.
enum class PlanStatus {
  kOk = 0,                 // a new, validated trajectory
  kHolding = 1,            // at the goal: a validated hold trajectory
  kInvalidInput = 2,       // non-finite state or goal, bad slot, bad formation
  kOptimizerFailed = 3,    // L-BFGS ended in an unusable state
  kNonFinite = 4,          // the optimized trajectory has NaN/inf
  kLimitsViolated = 5,     // speed or acceleration above the limits (with tolerance)
  kObstacleCollision = 6,  // the fine check found an obstacle within agent_radius
  kAgentCollision = 7,     // the fine check found another agent within 2 * agent_radius (+ margin)
  // The plan with the formation failed its check (diagnostics.first_failure says how); a plan
  // without the formation term passed it: safety is never traded for the formation.
  kWithoutFormation = 8,
  // No plan passed the check: the trajectory is a stop from the start state, then a hold
  // (stoppingTrajectory); diagnostics.first_failure and .stop_check say why and how it fared.
  kStopping = 9,
  // No new plan passed the check, but the rest of the committed trajectory (from start_time)
  // still does: it is kept, re-stamped, so the others' prediction of this agent stays right.
  kContinuing = 10,
};
const char* toString(PlanStatus status);
// A validated trajectory: kOk, kHolding, kWithoutFormation, kContinuing.
inline bool isUsable(PlanStatus s) {
  return s == PlanStatus::kOk || s == PlanStatus::kHolding || s == PlanStatus::kWithoutFormation ||
         s == PlanStatus::kContinuing;
}
// A trajectory the agent flies and broadcasts: usable, or the stop of kStopping.
inline bool isCommittable(PlanStatus s) { return isUsable(s) || s == PlanStatus::kStopping; }

struct PlanDiagnostics {
  LbfgsStatus lbfgs_status = LbfgsStatus::kInvalidParameters;
  PathStatus path_status = PathStatus::kInvalidInput;
  bool detour = false;  // the guide path was searched to the goal (PlannerInput::detour)
  int iterations = 0;
  int evaluations = 0;
  int attempts = 0;  // optimizations run (a failed fine check retries once, per formation mode)
  int pieces = 0;
  int neighbors_usable = 0;        // neighbours avoided (every one with a valid trajectory)
  int neighbors_stale = 0;         // of those, stale: kept out of the formation, owed a margin
  int ofps_valid_stamps = 0;       // stamps with a formation target (0 for the baselines)
  double ofps_mean_inliers = 0.0;  // mean RANSAC inlier count over the valid stamps
  double ofps_ms = 0.0;            // wall time in OFPS (0 without a clock, 0 for the baselines)
  // The Laplacian baselines (0 for kOfps): stamps with a term, mean agents in their graphs (own
  // included), mean neighbours rejected by the clique test per stamp, and the wall time spent
  // predicting the others and building the graphs.
  int laplacian_stamps = 0;
  double laplacian_mean_agents = 0.0;
  double laplacian_mean_rejected = 0.0;
  double laplacian_ms = 0.0;
  double optimize_ms = 0.0;  // wall time in path search + L-BFGS + validation
  double cost = 0.0;         // final total cost
  IntegralPenaltyBreakdown penalties;
  double formation_cost = 0.0;
  double min_obstacle_distance = 0.0;  // m, from the fine check
  double min_agent_distance = 0.0;     // m, from the fine check, less a stale neighbour's margin
  double max_speed = 0.0;              // m/s, from the fine check
  // kWithoutFormation, kStopping: why the plan with the formation failed (kOk otherwise).
  PlanStatus first_failure = PlanStatus::kOk;
  // kStopping: the fine check of the stop itself (kOk, or what it would run into).
  PlanStatus stop_check = PlanStatus::kOk;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  Trajectory trajectory;  // valid when isCommittable(status)
  OfpsResult ofps;        // formation targets of this cycle (for logs and plots)
  PlanDiagnostics diagnostics;
};

// Returns monotonic seconds; used only to fill the timing diagnostics.
using PlannerClock = double (*)();

class Planner {
 public:
  explicit Planner(PlannerParams params = {}, PlannerClock clock = nullptr);

  const PlannerParams& params() const { return params_; }
  void setParams(const PlannerParams& params) { params_ = params; }

  // One planning cycle. Keeps the OFPS registration between cycles for temporal consistency.
  // When the plan fails its fine check: the same without the formation term, then a stop.
  PlanResult plan(const PlannerInput& input);

 private:
  struct Problem;  // one cycle's fixed data (defined in planner.cpp)

  bool checkInput(const PlannerInput& input) const;
  PlanResult hold(const PlannerInput& input);
  // The formation targets, the initial guess and the optimization with its fine check.
  PlanResult optimize(const PlannerInput& input, bool with_formation);
  PathStatus initialGuess(const PlannerInput& input, Problem& problem);
  PlanStatus validate(const Trajectory& traj, const Problem& problem, PlanDiagnostics& diag) const;
  // The baselines' formation term for this cycle (planner_baselines.cpp): predictions at the
  // stamps, the graphs, and the term wired into `cost`.
  void prepareLaplacian(const PlannerInput& input, const std::vector<double>& stamps,
                        PlanCostSetup& cost, PlanDiagnostics& diag);
  const EdgeMask* sparseMask(const Eigen::Matrix3Xd& desired);
  double now() const { return clock_ != nullptr ? clock_() : 0.0; }

  PlannerParams params_;
  PlannerClock clock_;
  MincoS3 minco_;  // the hold trajectory at the goal
  PlanCost cost_;
  PathSearch path_search_;
  SwarmPredictor swarm_;
  OfpsState ofps_state_;
  // The baselines: this cycle's predictions and term, and the sparse mask with the formation and
  // fraction it was built for (rebuilt when either changes).
  PredictedNeighbors laplacian_prediction_;
  LaplacianFormation laplacian_;
  EdgeMask sparse_mask_;
  Eigen::Matrix3Xd sparse_mask_formation_;
  double sparse_mask_fraction_ = 0.0;
  mutable std::vector<std::pair<int, double>> validation_needed_;  // validate()'s workspace
};

}  // namespace flip::planning
