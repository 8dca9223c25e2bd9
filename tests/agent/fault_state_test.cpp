// agent::FaultState: every fault kind as the world's command assigns it, its expiry, and the
// motion it flies.
#include "flip/agent/fault_state.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

using protocol::Fault;
using protocol::FaultKind;

Eigen::Matrix3d movingAt(const Eigen::Vector3d& p) {
  Eigen::Matrix3d state = Eigen::Matrix3d::Zero();
  state.col(0) = p;
  state.col(1) = Eigen::Vector3d(1.0, 0.0, 0.0);
  return state;
}

TEST(FaultStateTest, WithoutAFaultTheAgentPlansAndPublishes) {
  FaultState f;
  EXPECT_FALSE(f.active());
  EXPECT_TRUE(f.plans());
  EXPECT_TRUE(f.publishes());
  EXPECT_TRUE(f.formationEnabled());
  EXPECT_FALSE(f.motion(movingAt(Eigen::Vector3d::Zero()), 0.0, 10.0).has_value());
  EXPECT_FALSE(f.expire(100.0));
}

TEST(FaultStateTest, EachKindDecidesPlanningPublishingAndTheFormationTerm) {
  struct Row {
    FaultKind kind;
    bool plans, publishes, formation, moves;
  };
  const Row rows[] = {
      {FaultKind::kHover, false, true, true, true},
      {FaultKind::kDrift, false, true, true, true},
      {FaultKind::kWander, false, true, true, true},
      {FaultKind::kIgnoreFormation, true, true, false, false},
      {FaultKind::kSilent, false, false, true, false},
      {FaultKind::kCrash, false, false, true, false},
  };
  for (const Row& row : rows) {
    FaultState f;
    f.assign(Fault{row.kind}, 1.0, Eigen::Vector3d::Zero());
    SCOPED_TRACE(protocol::toString(row.kind));
    EXPECT_TRUE(f.active());
    EXPECT_EQ(f.kind(), row.kind);
    EXPECT_EQ(f.plans(), row.plans);
    EXPECT_EQ(f.publishes(), row.publishes);
    EXPECT_EQ(f.formationEnabled(), row.formation);
    EXPECT_EQ(f.motion(movingAt(Eigen::Vector3d(1, 2, 3)), 2.0, 10.0).has_value(), row.moves);
  }
}

TEST(FaultStateTest, HoverHoldsWhereTheAgentIsAtRest) {
  FaultState f;
  f.assign(Fault{FaultKind::kHover}, 0.0, Eigen::Vector3d::Zero());
  const auto m = f.motion(movingAt(Eigen::Vector3d(1, 2, 3)), 4.0, 10.0);
  ASSERT_TRUE(m.has_value());
  EXPECT_DOUBLE_EQ(m->startTime(), 4.0);
  for (double t : {4.0, 9.0, 14.0}) {
    EXPECT_LT((m->positionAt(t) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12) << t;
    EXPECT_LT(m->velocityAt(t).norm(), 1e-12) << t;
  }
}

TEST(FaultStateTest, DriftFliesTheCommandedVelocity) {
  Fault drift{FaultKind::kDrift};
  drift.drift_velocity_mps = Eigen::Vector3d(0.1, -0.2, 0.3);
  FaultState f;
  f.assign(drift, 0.0, Eigen::Vector3d::Zero());
  const auto m = f.motion(movingAt(Eigen::Vector3d(1, 2, 3)), 4.0, 10.0);
  ASSERT_TRUE(m.has_value());
  EXPECT_LT((m->positionAt(6.0) - Eigen::Vector3d(1.2, 1.6, 3.6)).norm(), 1e-12);
  EXPECT_LT((m->velocityAt(5.0) - drift.drift_velocity_mps).norm(), 1e-12);
}

TEST(FaultStateTest, WanderHopsStayInTheDiscAroundWhereTheFaultBeganAndFollowTheSeed) {
  Fault wander{FaultKind::kWander};
  wander.wander_radius_m = 2.0;
  wander.wander_speed_mps = 0.5;
  wander.wander_seed = 99;
  const Eigen::Vector3d origin(5.0, -1.0, 2.0);
  FaultState a;
  FaultState b;
  a.assign(wander, 3.0, origin);
  b.assign(wander, 3.0, origin);
  Eigen::Matrix3d state = movingAt(origin);
  for (int hop = 0; hop < 20; ++hop) {
    const auto ma = a.motion(state, 3.0 + hop, 10.0);
    const auto mb = b.motion(state, 3.0 + hop, 10.0);
    ASSERT_TRUE(ma && mb);
    const Eigen::Vector3d end = ma->positionAt(ma->endTime());
    EXPECT_LT((end - mb->positionAt(mb->endTime())).norm(), 1e-12);  // same seed, same hops
    EXPECT_LE((end - origin).head<2>().norm(), 2.0 + 1e-9);
    EXPECT_NEAR(end.z(), origin.z(), 1e-9);
    EXPECT_LT(ma->velocityAt(ma->endTime()).norm(), 1e-9);  // rest to rest
  }
  // Another seed, other hops.
  FaultState fresh;
  fresh.assign(wander, 3.0, origin);
  wander.wander_seed = 100;
  FaultState other;
  other.assign(wander, 3.0, origin);
  const auto m99 = fresh.motion(state, 3.0, 10.0);
  const auto m100 = other.motion(state, 3.0, 10.0);
  ASSERT_TRUE(m99 && m100);
  EXPECT_GT((m99->positionAt(m99->endTime()) - m100->positionAt(m100->endTime())).norm(), 1e-6);
}

TEST(FaultStateTest, AFiniteFaultEndsAtItsDurationAndAnEndlessOneNever) {
  Fault hover{FaultKind::kHover};
  hover.duration_s = 2.0;
  FaultState f;
  f.assign(hover, 5.0, Eigen::Vector3d::Zero());
  EXPECT_FALSE(f.expire(6.9));
  EXPECT_TRUE(f.active());
  EXPECT_TRUE(f.expire(7.0));
  EXPECT_FALSE(f.active());
  EXPECT_TRUE(f.plans());
  EXPECT_FALSE(f.expire(8.0));  // only the call that ends it says so

  FaultState crash;
  crash.assign(Fault{FaultKind::kCrash}, 5.0, Eigen::Vector3d::Zero());
  EXPECT_FALSE(crash.expire(1e9));
  EXPECT_FALSE(crash.publishes());
}

TEST(FaultStateTest, ANewAssignmentReplacesTheFaultInForce) {
  FaultState f;
  f.assign(Fault{FaultKind::kSilent}, 1.0, Eigen::Vector3d::Zero());
  EXPECT_FALSE(f.publishes());
  f.assign(Fault{FaultKind::kIgnoreFormation}, 2.0, Eigen::Vector3d::Zero());
  EXPECT_TRUE(f.publishes());
  EXPECT_FALSE(f.formationEnabled());
  f.assign(Fault{}, 3.0, Eigen::Vector3d::Zero());
  EXPECT_FALSE(f.active());
}

}  // namespace
}  // namespace flip::agent
