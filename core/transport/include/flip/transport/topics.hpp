// The DDS topic names of the runtime's messages (docs/topics.md), for what names topics outside
// the transport: permissions documents, tools.
#pragma once

#include <vector>

#include "flip/protocol/messages.hpp"
#include "flip/protocol/validation.hpp"

namespace flip::transport {

// Topic of AgentTrajectory, ClockTick, GroundTruth, ObstacleMap, Event or Command, e.g.
// "rt/flip/trajectory".
template <typename T>
const char* topicName();

// Every topic of the runtime with the role that may publish it (TopicTraits::kPublisher).
struct TopicInfo {
  const char* name;
  protocol::PublisherRole publisher;
};
std::vector<TopicInfo> runtimeTopics();

}  // namespace flip::transport
