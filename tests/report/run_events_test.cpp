#include "flip/report/run_events.hpp"

#include <gtest/gtest.h>

namespace flip::report {
namespace {

TEST(RunEventsTest, KeepsCollisionStartsFaultsDownsAndCommandsOnly) {
  const RunEvents e = parseEventLines({
      R"({"type":"event","kind":"agent_up","sim_time":0.0,"agent":3,"other":null})",
      R"({"type":"map","version":1})",
      R"({"type":"command","kind":"start","sim_time":0.0})",
      R"({"type":"event","kind":"collision_agent","sim_time":4.0,"agent":3,"other":5,"position":[1,2,3],"counted_start":true})",
      R"({"type":"event","kind":"collision_agent","sim_time":4.5,"agent":3,"other":5,"counted_start":false})",
      R"({"type":"event","kind":"collision_obstacle","sim_time":6.0,"agent":7,"other":null,"counted_start":true})",
      R"({"type":"event","kind":"fault_start","sim_time":3.0,"agent":9,"detail":"hover"})",
      R"({"type":"event","kind":"agent_down","sim_time":8.0,"agent":11})",
      R"({"type":"event","kind":"agent_up","sim_time":13.0,"agent":11})",
      R"({"type":"command","kind":"goal_change","sim_time":20.0})",
      R"({"type":"command","kind":"fault","sim_time":3.0,"target":9})",
      R"({"type":"recorder","record":"start","sim_time":0.0})",
      R"({"type":"event","kind":"collision_ag)",
      R"({"type":"event","kind":"fault_end","sim_time":"late","agent":9})",
  });
  ASSERT_EQ(e.events.size(), 6u);
  EXPECT_EQ(e.events[0].kind, "collision_agent");
  EXPECT_EQ(e.events[0].event_class, "collision");
  EXPECT_EQ(e.events[0].agents, (std::vector<int>{3, 5}));
  EXPECT_EQ(e.events[0].label, "agents 3 and 5 collide");
  ASSERT_TRUE(e.events[0].position.has_value());
  EXPECT_EQ(e.events[0].position->z(), 3.0);
  EXPECT_EQ(e.events[1].label, "agent 7 hits an obstacle");
  EXPECT_EQ(e.events[2].event_class, "fault");
  EXPECT_EQ(e.events[2].label, "agent 9 turns abnormal (hover)");
  EXPECT_EQ(e.events[3].event_class, "down");
  EXPECT_EQ(e.events[4].label, "agent 11 is back");
  EXPECT_EQ(e.events[4].t, 13.0);
  EXPECT_EQ(e.events[5].event_class, "command");
  EXPECT_EQ(e.events[5].label, "new goal");
  EXPECT_EQ(e.bad_lines, 2);  // the half-written line and the one with a text time
}

}  // namespace
}  // namespace flip::report
