// An agent on another host than the first leaves after the stop once the recorder has gone.
#include "flip/agent/part_exit.hpp"

#include <gtest/gtest.h>

namespace flip::agent {
namespace {

TEST(PartExit, NeverBeforeTheStopEvenWithoutARecorder) {
  const PartExit exit(30.0);
  EXPECT_FALSE(exit.due(100.0, false));
}

TEST(PartExit, AfterTheStopWhenTheRecorderHasGone) {
  PartExit exit(30.0);
  exit.stopped(10.0);
  EXPECT_FALSE(exit.due(11.0, true));
  EXPECT_TRUE(exit.due(11.0, false));
}

TEST(PartExit, AtTheLatestTheLingerAfterTheFirstStop) {
  PartExit exit(30.0);
  exit.stopped(10.0);
  exit.stopped(25.0);  // a repeated stop (a restarted world sends its history again)
  EXPECT_FALSE(exit.due(39.9, true));
  EXPECT_TRUE(exit.due(40.0, true));
}

}  // namespace
}  // namespace flip::agent
