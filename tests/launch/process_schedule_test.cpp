// The launcher's schedule of agent kills and starts, and its sim clock estimate.
#include "flip/launch/process_schedule.hpp"

#include <gtest/gtest.h>

namespace {

using flip::launch::ProcessAction;
using flip::launch::ProcessFault;
using Kind = ProcessAction::Kind;

TEST(ProcessActions, KillsRestartsAndLateJoinsInTimeOrderWithKillsFirst) {
  const std::vector<ProcessFault> faults = {
      {true, 3, 8.0, 12.0},           // kill and restart
      {false, 5, 4.0, std::nullopt},  // late join
      {true, 1, 12.0, std::nullopt},  // kill for good, at the restart's instant
  };
  const std::vector<ProcessAction> expected = {
      {Kind::kStart, 5, 4.0, false},
      {Kind::kKill, 3, 8.0, false},
      {Kind::kKill, 1, 12.0, false},
      {Kind::kStart, 3, 12.0, true},
  };
  EXPECT_EQ(flip::launch::processActions(faults), expected);
  EXPECT_EQ(flip::launch::lateJoiners(faults), std::set<int>{5});
}

TEST(ProcessActions, ARecorderKillBecomesAKillAndAResumingStart) {
  using flip::launch::ScheduledProcess;
  const std::vector<ProcessFault> faults = {
      {true, 0, 6.0, 9.0, ScheduledProcess::kRecorder},
      {true, 0, 7.0, std::nullopt},  // agent 0, killed for good
  };
  const std::vector<ProcessAction> expected = {
      {Kind::kKill, 0, 6.0, false, ScheduledProcess::kRecorder},
      {Kind::kKill, 0, 7.0, false, ScheduledProcess::kAgent},
      {Kind::kStart, 0, 9.0, true, ScheduledProcess::kRecorder},
  };
  EXPECT_EQ(flip::launch::processActions(faults), expected);
  EXPECT_TRUE(flip::launch::lateJoiners(faults).empty());
}

TEST(ProcessActions, DueActionsCountsFromTheNextOne) {
  const std::vector<ProcessAction> actions = {
      {Kind::kKill, 0, 1.0, false}, {Kind::kKill, 1, 2.0, false}, {Kind::kStart, 0, 3.0, true}};
  EXPECT_EQ(flip::launch::dueActions(actions, 0, 0.5), 0u);
  EXPECT_EQ(flip::launch::dueActions(actions, 0, 2.0), 2u);
  EXPECT_EQ(flip::launch::dueActions(actions, 2, 2.9), 0u);
  EXPECT_EQ(flip::launch::dueActions(actions, 2, 3.0), 1u);
  EXPECT_EQ(flip::launch::dueActions(actions, 3, 99.0), 0u);
}

TEST(SimClockEstimate, ExtrapolatesAtTheMeasuredRateAndNoFurtherThanItsLimit) {
  flip::launch::SimClockEstimate clock(/*nominal_rate=*/1.0, /*max_extrapolation_s=*/2.0);
  EXPECT_FALSE(clock.at(0.0).has_value());
  clock.observe(10.0, 4.0);
  EXPECT_DOUBLE_EQ(*clock.at(10.5), 4.5);  // the nominal rate until a second reading
  clock.observe(11.0, 4.5);                // the flight runs at half real time
  EXPECT_DOUBLE_EQ(*clock.at(11.0), 4.5);
  EXPECT_DOUBLE_EQ(*clock.at(12.0), 5.0);
  EXPECT_DOUBLE_EQ(*clock.at(20.0), 5.5);  // a stalled recorder: 2 s of wall past it at most
  clock.observe(11.5, 4.5);                // an unchanged reading changes nothing
  EXPECT_DOUBLE_EQ(*clock.at(12.0), 5.0);
  EXPECT_DOUBLE_EQ(*clock.lastReading(), 4.5);
}

TEST(SimClockEstimate, ExtrapolatesWithoutItsLimitWhileTheRecorderIsDownOnSchedule) {
  flip::launch::SimClockEstimate clock(1.0, 2.0);
  clock.observe(0.0, 0.0);
  clock.observe(1.0, 0.5);
  clock.setRecorderAbsent(true);
  EXPECT_DOUBLE_EQ(*clock.at(9.0), 4.5);  // 8 s of wall at the measured half rate
  clock.setRecorderAbsent(false);
  EXPECT_DOUBLE_EQ(*clock.at(9.0), 1.5);
  clock.observe(9.5, 4.6);  // the restarted recorder's first reading continues the rate
  EXPECT_DOUBLE_EQ(*clock.at(10.5), 4.6 + (4.6 - 0.5) / 8.5);
}

TEST(SimClockEstimate, AClockThatGoesBackStartsTheRateAfresh) {
  flip::launch::SimClockEstimate clock(2.0);
  clock.observe(0.0, 10.0);
  clock.observe(1.0, 10.5);
  clock.observe(2.0, 1.0);                // a restarted recorder
  EXPECT_DOUBLE_EQ(*clock.at(2.5), 2.0);  // nominal rate again
}

}  // namespace
