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

TEST(SimClockEstimate, GoesOnAtTheNominalRateWhileAServiceIsDownOnSchedule) {
  flip::launch::SimClockEstimate clock(1.0, 2.0);
  clock.observe(0.0, 0.0);
  clock.observe(1.0, 0.9);  // the world died 0.1 s before this reading: a rate too low
  clock.setUnobserved(true, 1.0);
  clock.observe(2.0, 0.9);                      // the recorder writes the frozen time again
  EXPECT_DOUBLE_EQ(*clock.at(9.0), 0.9 + 8.0);  // 8 s at the agents' rate, past the 2 s limit
  clock.setUnobserved(false, 9.0);
  EXPECT_DOUBLE_EQ(*clock.at(9.0), 8.9);  // and on from there
  EXPECT_DOUBLE_EQ(*clock.at(10.0), 9.9);
  clock.observe(10.5, 10.4);  // the readings of the new world's clock
  clock.observe(11.5, 11.4);
  EXPECT_DOUBLE_EQ(*clock.at(12.0), 11.9);
}

TEST(SimClockEstimate, NeverRunsFasterThanTheScenariosFactor) {
  flip::launch::SimClockEstimate clock(1.0);
  clock.observe(0.0, 9.8);   // a stale reading
  clock.observe(1.0, 16.2);  // and the flight's time: 6.4 sim s in one wall s
  EXPECT_DOUBLE_EQ(*clock.at(2.0), 17.2);
}

TEST(SimClockEstimate, AClockThatGoesBackStartsTheRateAfresh) {
  flip::launch::SimClockEstimate clock(2.0);
  clock.observe(0.0, 10.0);
  clock.observe(1.0, 10.5);
  clock.observe(2.0, 1.0);                // a restarted recorder
  EXPECT_DOUBLE_EQ(*clock.at(2.5), 2.0);  // nominal rate again
}

}  // namespace
