#include "flip/planning/planner.hpp"
#include "flip/planning/planner_params.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>

namespace flip::planning {
namespace {

// Vertical cylinders plus a floor at z = 0, exact signed distance.
class PillarField final : public DistanceField {
 public:
  void add(double x, double y, double r) { pillars_.push_back({x, y, r}); }
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const override {
    double best = p.z();
    Eigen::Vector3d g(0, 0, 1);
    for (const auto& c : pillars_) {
      const Eigen::Vector2d d(p.x() - c[0], p.y() - c[1]);
      const double dist = d.norm() - c[2];
      if (dist < best) {
        best = dist;
        g << d / std::max(d.norm(), 1e-9), 0.0;
      }
    }
    if (grad) *grad = g;
    return best;
  }

 private:
  std::vector<std::array<double, 3>> pillars_;
};

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Eigen::Matrix3d stateAt(const Eigen::Vector3d& p) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s.col(0) = p;
  return s;
}

TEST(PlannerTest, TakesOneAgentAroundAPillarToItsGoalWithinLimits) {
  PillarField field;
  field.add(5.0, 0.1, 0.6);
  field.add(10.0, -0.3, 0.6);
  PlannerParams params;
  Planner planner(params, &steadySeconds);
  const Eigen::Vector3d goal(16.0, 0.0, 1.5);
  Eigen::Matrix3d state = stateAt({0.0, 0.0, 1.5});
  double t = 0.0;
  Trajectory committed;
  double min_clearance = 1e9, max_speed = 0.0;
  bool reached = false;
  for (int cycle = 0; cycle < 40 && !reached; ++cycle) {
    PlannerInput in;
    in.start_time = t;
    in.start_state = state;
    in.goal = goal;
    in.field = &field;
    const PlanResult r = planner.plan(in);
    if (isUsable(r.status)) committed = r.trajectory;
    ASSERT_FALSE(committed.empty()) << toString(r.status);
    // Fly the committed trajectory for one replanning period (1 s), checking it finely.
    const double period = 1.0;
    for (double s = 0.0; s <= period; s += 0.01) {
      const double tr = t + s - committed.startTime();
      min_clearance = std::min(min_clearance, field.distance(committed.position(tr), nullptr));
      max_speed = std::max(max_speed, committed.velocity(tr).norm());
    }
    t += period;
    state = committed.stateAt(t - committed.startTime());
    reached = (state.col(0) - goal).norm() < 0.3 && state.col(1).norm() < 0.2;
  }
  EXPECT_TRUE(reached) << "final position " << state.col(0).transpose();
  EXPECT_GT(min_clearance, params.agent_radius);
  EXPECT_LT(max_speed, params.max_vel * (1.0 + params.limit_tolerance));
}

TEST(PlannerTest, AvoidsAnotherAgentFlyingHeadOn) {
  // The other agent flies from x = 8 to x = 0, 0.2 m beside our straight line, at 1.5 m/s.
  // (An exactly collinear encounter has no lateral gradient to break the symmetry.)
  Coefficients c = Coefficients::Zero(6, 3);
  c(0, 0) = 8.0;
  c(1, 0) = -1.5;
  c(0, 1) = 0.2;
  c(0, 2) = 1.5;
  const Trajectory other(0.0, Eigen::VectorXd::Constant(1, 8.0 / 1.5), c);
  PlannerParams params;
  Planner planner(params);
  PlannerInput in;
  in.start_time = 0.0;
  in.start_state = stateAt({0.0, 0.0, 1.5});
  in.goal = Eigen::Vector3d(8.0, 0.0, 1.5);
  in.neighbors = {Neighbor{1, &other}};
  const PlanResult r = planner.plan(in);
  ASSERT_TRUE(isUsable(r.status)) << toString(r.status);
  double min_sep = 1e9;
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.01) {
    min_sep = std::min(min_sep, (r.trajectory.position(t) - other.positionAt(t)).norm());
  }
  EXPECT_GT(min_sep, 2.0 * params.agent_radius);
  EXPECT_GE(r.diagnostics.min_agent_distance, 2.0 * params.agent_radius);
}

TEST(PlannerTest, FollowsItsOptimalFormationPosition) {
  // Three neighbours hover in a triangle; the desired formation puts us at the fourth corner of a
  // square. Our own goal is elsewhere, so only the formation term pulls us towards the corner.
  Eigen::Matrix3Xd desired(3, 5);
  desired << 0, 2, 0, 2, 1, 0, 0, 2, 2, 1, 0, 0, 0, 0, 1;
  std::vector<Trajectory> hover;
  for (int k = 0; k < 5; ++k) {
    if (k == 3) continue;
    Coefficients c = Coefficients::Zero(6, 3);
    c.row(0) = (desired.col(k) + Eigen::Vector3d(10, 0, 1)).transpose();
    hover.emplace_back(0.0, Eigen::VectorXd::Constant(1, 20.0), c);
  }
  std::vector<Neighbor> neighbors;
  int slot = 0;
  for (int k = 0; k < 5; ++k) {
    if (k == 3) continue;
    neighbors.push_back({k, &hover[slot++]});
  }
  PlannerParams params;
  Planner planner(params);
  PlannerInput in;
  in.start_time = 0.0;
  in.start_state = stateAt({12.0, 2.0, 2.5});
  in.goal = Eigen::Vector3d(12.0, 2.0, 2.5);  // on the spot, but not holding: we start moving
  in.start_state(0, 1) = 0.5;
  in.desired_formation = &desired;
  in.self_slot = 3;
  in.neighbors = neighbors;
  const PlanResult r = planner.plan(in);
  ASSERT_TRUE(isUsable(r.status)) << toString(r.status);
  ASSERT_GT(r.diagnostics.ofps_valid_stamps, 0);
  const Eigen::Vector3d expected(12.0, 2.0, 1.0);
  for (const OfpsStamp& s : r.ofps.stamps) {
    if (s.valid) {
      EXPECT_LT((s.ofp - expected).norm(), 1e-6);
    }
  }
  // The trajectory bends towards the formation position compared with the same plan without J_f.
  auto meanDistanceToOfp = [&](const Trajectory& traj) {
    double sum = 0.0;
    for (const OfpsStamp& s : r.ofps.stamps) sum += (traj.positionAt(s.time) - expected).norm();
    return sum / r.ofps.stamps.size();
  };
  PlannerParams no_formation = params;
  no_formation.formation_enabled = false;
  Planner baseline(no_formation);
  const PlanResult b = baseline.plan(in);
  ASSERT_TRUE(isUsable(b.status)) << toString(b.status);
  EXPECT_LT(meanDistanceToOfp(r.trajectory), 0.8 * meanDistanceToOfp(b.trajectory));
}

Trajectory hoverAt(const Eigen::Vector3d& p, double t0, double duration = 20.0) {
  Coefficients c = Coefficients::Zero(6, 3);
  c.row(0) = p.transpose();
  return Trajectory(t0, Eigen::VectorXd::Constant(1, duration), c);
}

TEST(PlannerTest, EveryPlanEndsAtRestAtItsTarget) {
  PillarField field;
  field.add(5.0, 0.3, 0.5);
  Planner planner;
  PlannerInput in;
  in.start_time = 0.0;
  in.start_state = stateAt({0.0, 0.0, 1.5});
  in.start_state(0, 1) = 1.0;
  in.goal = Eigen::Vector3d(30.0, 0.0, 1.5);  // beyond the horizon: a local target
  in.field = &field;
  const PlanResult r = planner.plan(in);
  ASSERT_TRUE(isUsable(r.status)) << toString(r.status);
  const double end = r.trajectory.duration();
  EXPECT_LT(r.trajectory.velocity(end).norm(), 1e-6);
  EXPECT_LT(r.trajectory.acceleration(end).norm(), 1e-6);
  EXPECT_NEAR((r.trajectory.position(end) - in.start_state.col(0)).norm(), 7.5, 0.5);
}

TEST(PlannerTest, WhenNoPlanCanPassTheCheckItStopsFromItsStateAndSaysSo) {
  // Flying at 2.4 m/s, above max_vel with its tolerance: every plan from this state fails the
  // check at once. The agent must not keep an old trajectory: it brakes and holds.
  PlannerParams params;
  params.max_vel = 1.5;  // x 1.3 tolerance = 1.95 m/s
  Planner planner(params);
  PlannerInput in;
  in.start_time = 1.0;
  in.start_state = stateAt({0.0, 0.0, 1.5});
  in.start_state(0, 1) = 2.4;
  in.goal = Eigen::Vector3d(20.0, 0.0, 1.5);
  const PlanResult r = planner.plan(in);
  ASSERT_EQ(r.status, PlanStatus::kStopping) << toString(r.status);
  EXPECT_TRUE(isCommittable(r.status));
  EXPECT_FALSE(isUsable(r.status));
  EXPECT_EQ(r.diagnostics.first_failure, PlanStatus::kLimitsViolated);
  EXPECT_EQ(r.diagnostics.stop_check, PlanStatus::kLimitsViolated);
  const Trajectory& stop = r.trajectory;
  EXPECT_DOUBLE_EQ(stop.startTime(), 1.0);
  EXPECT_LT((stop.stateAt(0.0) - in.start_state).norm(), 1e-9);  // from its own state
  EXPECT_LT(stop.velocity(stop.duration()).norm(), 1e-9);        // to rest
  EXPECT_GE(stop.duration(), params.hold_duration_s);            // and a hold there
  double max_acc = 0.0;
  for (double t = 0.0; t <= stop.duration(); t += 0.01) {
    max_acc = std::max(max_acc, stop.acceleration(t).norm());
  }
  EXPECT_LE(max_acc, params.max_acc * (1.0 + params.limit_tolerance));
}

TEST(PlannerTest, KeepsTheCommittedTrajectoryWhenNoNewPlanPassesButItDoes) {
  // Boxed in by six hovering neighbours 0.45 m away (the check wants 0.4): any plan towards the
  // goal fails, while the agent's committed hover still passes and is kept from the start time.
  const Eigen::Vector3d p0(0.0, 0.0, 1.5);
  std::vector<Trajectory> box;
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0.45, 0, 0), Eigen::Vector3d(-0.45, 0, 0), Eigen::Vector3d(0, 0.45, 0),
        Eigen::Vector3d(0, -0.45, 0), Eigen::Vector3d(0, 0, 0.45), Eigen::Vector3d(0, 0, -0.45)}) {
    box.push_back(hoverAt(p0 + d, 0.0));
  }
  std::vector<Neighbor> neighbors;
  for (int k = 0; k < 6; ++k) neighbors.push_back({k + 1, &box[static_cast<size_t>(k)]});
  const Trajectory committed = hoverAt(p0, 0.0, 10.0);
  Planner planner;
  PlannerInput in;
  in.start_time = 1.0;
  in.start_state = stateAt(p0);
  in.goal = Eigen::Vector3d(20.0, 0.0, 1.5);
  in.neighbors = neighbors;
  in.committed = &committed;
  const PlanResult r = planner.plan(in);
  ASSERT_EQ(r.status, PlanStatus::kContinuing) << toString(r.status);
  EXPECT_TRUE(isUsable(r.status));
  EXPECT_EQ(r.diagnostics.first_failure, PlanStatus::kAgentCollision);
  EXPECT_DOUBLE_EQ(r.trajectory.startTime(), 1.0);
  EXPECT_NEAR(r.trajectory.endTime(), 10.0, 1e-9);
  EXPECT_LT((r.trajectory.positionAt(5.0) - p0).norm(), 1e-12);
  // Without a committed trajectory the same cycle ends in a stop where it is.
  in.committed = nullptr;
  const PlanResult stop = planner.plan(in);
  EXPECT_EQ(stop.status, PlanStatus::kStopping);
  EXPECT_EQ(stop.diagnostics.stop_check, PlanStatus::kOk);
}

TEST(PlannerTest, AnAgentThatStartsInsideTheClearanceMayPlanItsWayOut) {
  // 0.3 m from a hovering neighbour, closer than the 0.4 m the check wants: a plan that never
  // gets closer than it starts is valid, or two agents that touched could never part.
  const Trajectory neighbour = hoverAt(Eigen::Vector3d(0.3, 0.0, 1.5), 0.0);
  PlannerParams params;
  Planner planner(params);
  PlannerInput in;
  in.start_time = 1.0;
  in.start_state = stateAt({0.0, 0.0, 1.5});
  in.goal = Eigen::Vector3d(0.0, 6.0, 1.5);
  in.neighbors = {Neighbor{1, &neighbour}};
  const PlanResult r = planner.plan(in);
  ASSERT_TRUE(isUsable(r.status)) << toString(r.status);
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.01) {
    EXPECT_GE((r.trajectory.position(t) - Eigen::Vector3d(0.3, 0.0, 1.5)).norm(), 0.3 - 0.011) << t;
  }
}

TEST(TrajectoryRemainderTest, TheRemainderIsTheSameMotionFromItsStart) {
  Coefficients c = Coefficients::Zero(12, 3);
  c.row(0) << 0, 0, 1;
  c.row(1) << 1, 0.5, 0;
  c.row(2) << 0.2, -0.1, 0.05;
  c.row(3) << 0.01, 0.02, 0;
  c.row(6) << 1.21, 0.42, 1.05;  // the second piece continues the first's end state
  c.row(7) << 1.43, 0.36, 0.1;
  Eigen::VectorXd T(2);
  T << 1.0, 2.0;
  const Trajectory t(5.0, T, c);
  for (double from : {5.0, 5.3, 6.0, 6.7}) {
    const Trajectory rest = t.remainderFrom(from);
    ASSERT_FALSE(rest.empty()) << from;
    EXPECT_DOUBLE_EQ(rest.startTime(), from);
    EXPECT_NEAR(rest.endTime(), t.endTime(), 1e-12);
    for (double s = from; s <= t.endTime(); s += 0.05) {
      EXPECT_LT((rest.positionAt(s) - t.positionAt(s)).norm(), 1e-9) << from << " " << s;
      EXPECT_LT((rest.velocityAt(s) - t.velocityAt(s)).norm(), 1e-9) << from << " " << s;
    }
  }
  EXPECT_TRUE(t.remainderFrom(8.0).empty());
  EXPECT_EQ(t.remainderFrom(1.0).startTime(), 5.0);
}

TEST(PlannerTest, SafetyIsNeverTradedForTheFormation) {
  // The formation puts us exactly where an outlier hovers, and a huge formation weight pulls us
  // there: the plan with the formation fails its check, the one without it passes.
  Eigen::Matrix3Xd desired(3, 5);
  desired << 0, 2, 0, 2, 9, 0, 0, 2, 2, 9, 0, 0, 0, 0, 0;
  const Eigen::Vector3d offset(10, 0, 1.5);
  std::vector<Trajectory> hover;
  for (int k : {0, 1, 2}) hover.push_back(hoverAt(desired.col(k) + offset, 0.0));
  hover.push_back(hoverAt(desired.col(3) + offset, 0.0));  // slot 4, squatting on slot 3's spot
  std::vector<Neighbor> neighbors{{0, &hover[0]}, {1, &hover[1]}, {2, &hover[2]}, {4, &hover[3]}};
  PlannerParams params;
  params.w_formation = 1e7;
  params.formation_huber_m = 0.0;
  Planner planner(params);
  PlannerInput in;
  in.start_time = 0.0;
  in.start_state = stateAt(desired.col(3) + offset + Eigen::Vector3d(1.5, 0.0, 0.0));
  in.goal = in.start_state.col(0) + Eigen::Vector3d(0.0, 3.0, 0.0);
  in.desired_formation = &desired;
  in.self_slot = 3;
  in.neighbors = neighbors;
  const PlanResult r = planner.plan(in);
  ASSERT_EQ(r.status, PlanStatus::kWithoutFormation) << toString(r.status);
  EXPECT_TRUE(isUsable(r.status));
  EXPECT_EQ(r.diagnostics.first_failure, PlanStatus::kAgentCollision);
  EXPECT_GE(r.diagnostics.min_agent_distance, 2.0 * params.agent_radius);
}

TEST(PlannerTest, AStaleNeighbourIsStillAvoidedWithItsMargin) {
  // The neighbour's last trajectory is 10 s old and left it hovering on our straight line.
  const Trajectory stale = hoverAt(Eigen::Vector3d(4.0, 0.0, 1.5), 0.0, 2.0);
  PlannerParams params;
  Planner planner(params);
  PlannerInput in;
  in.start_time = 12.0;
  in.start_state = stateAt({0.0, 0.05, 1.5});
  in.goal = Eigen::Vector3d(8.0, 0.05, 1.5);
  in.neighbors = {Neighbor{1, &stale}};
  const PlanResult r = planner.plan(in);
  ASSERT_TRUE(isUsable(r.status)) << toString(r.status);
  EXPECT_EQ(r.diagnostics.neighbors_usable, 1);
  EXPECT_EQ(r.diagnostics.neighbors_stale, 1);
  double min_sep = 1e9;
  for (double t = 0.0; t <= r.trajectory.duration(); t += 0.01) {
    min_sep = std::min(min_sep, (r.trajectory.position(t) - Eigen::Vector3d(4.0, 0.0, 1.5)).norm());
  }
  // Two radii plus the full stale margin (0.6 m for an age of 10 s).
  EXPECT_GT(min_sep, 2.0 * params.agent_radius + params.prediction.stale_margin_max_m);
}

TEST(PlannerTest, HoldsAtTheGoal) {
  Planner planner;
  PlannerInput in;
  in.start_time = 3.0;
  in.start_state = stateAt({1.0, 2.0, 1.5});
  in.goal = Eigen::Vector3d(1.1, 2.0, 1.5);
  const PlanResult r = planner.plan(in);
  EXPECT_EQ(r.status, PlanStatus::kHolding);
  EXPECT_LT((r.trajectory.position(r.trajectory.duration()) - in.goal).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(r.trajectory.startTime(), 3.0);
}

TEST(PlannerTest, RejectsBadInput) {
  Planner planner;
  PlannerInput in;
  in.start_state = stateAt({0, 0, 1});
  in.goal = Eigen::Vector3d(NAN, 0, 1);
  EXPECT_EQ(planner.plan(in).status, PlanStatus::kInvalidInput);
  in.goal = Eigen::Vector3d(5, 0, 1);
  Eigen::Matrix3Xd desired = Eigen::Matrix3Xd::Zero(3, 4);
  in.desired_formation = &desired;
  in.self_slot = 7;
  EXPECT_EQ(planner.plan(in).status, PlanStatus::kInvalidInput);
}

TEST(PlannerParamsTest, ListsEveryBadParameter) {
  PlannerParams p;
  p.max_vel = -1.0;
  p.w_swarm = NAN;
  p.max_pieces = 1;
  const Status s = validateParams(p);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("planner.max_vel"), std::string::npos);
  EXPECT_NE(s.error().message.find("planner.w_swarm"), std::string::npos);
  EXPECT_NE(s.error().message.find("planner.max_pieces"), std::string::npos);
  EXPECT_TRUE(validateParams(PlannerParams{}).ok());
}

TEST(PlannerParamsTest, EverySettableParameterIsChecked) {
  // A negative value is out of range for every numeric parameter; the error names it.
  for (const std::string& name : plannerParamNames()) {
    if (name == "formation_enabled") continue;  // a switch: both values are valid
    PlannerParams p;
    ASSERT_TRUE(setPlannerParam(p, name, -1.0).ok()) << name;
    const Status s = validateParams(p);
    ASSERT_FALSE(s.ok()) << name << " = -1 passed the check";
    EXPECT_NE(s.error().message.find("planner." + name + ":"), std::string::npos)
        << name << ": " << s.error().message;
  }
}

}  // namespace
}  // namespace flip::planning
