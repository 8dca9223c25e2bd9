# ROS 2 package of FLIP's messages (see README.md). Not part of the FLIP build: copy or link this
# folder into a colcon workspace. The trajectory is keyed on the FLIP side; Jazzy and newer get the
# keyed IDL (rmw_fastrtps topic keys), older distributions the plain .msg (documentation only:
# Fast DDS does not match it with FLIP's keyed writers).
cmake_minimum_required(VERSION 3.8)
project(flip_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

set(FLIP_OLD_DISTROS foxy galactic humble iron)
if("$ENV{ROS_DISTRO}" IN_LIST FLIP_OLD_DISTROS)
  set(FLIP_TRAJECTORY_DEFAULT OFF)
else()
  set(FLIP_TRAJECTORY_DEFAULT ON)
endif()
option(FLIP_MSGS_KEYED_TRAJECTORY "Generate the keyed Trajectory (needs ROS 2 topic keys)" ${FLIP_TRAJECTORY_DEFAULT})
if(FLIP_MSGS_KEYED_TRAJECTORY)
  set(trajectory "${CMAKE_CURRENT_SOURCE_DIR}/keyed:msg/Trajectory.idl")
else()
  set(trajectory "msg/Trajectory.msg")
endif()

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/NetworkStats.msg"
  ${trajectory}
  "msg/Clock.msg"
  "msg/AgentState.msg"
  "msg/GroundTruth.msg"
  "msg/ObstacleMap.msg"
  "msg/Event.msg"
  "msg/Fault.msg"
  "msg/Command.msg")

ament_export_dependencies(rosidl_default_runtime)
ament_package()
