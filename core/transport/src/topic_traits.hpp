// Per message type: its wire type, topic name (ROS 2 style "rt/" prefix) and XML QoS profile.
// The DDS type names (flip_msgs::msg::dds_::<Type>_) come from the IDL module path. kTopicSlot
// numbers the topic for static endpoint discovery (static_discovery.hpp).
#pragma once

#include <cstdint>

#include "codec.hpp"
#include "flip/protocol/validation.hpp"

namespace flip::transport::detail {

template <typename T>
struct TopicTraits;

template <>
struct TopicTraits<protocol::AgentTrajectory> {
  using Wire = wire::Trajectory_;
  using PubSub = wire::Trajectory_PubSubType;
  static constexpr const char* kTopic = "rt/flip/trajectory";
  static constexpr uint16_t kTopicSlot = 0;  // static discovery (endpointSlot)
  static constexpr const char* kProfile = "flip_trajectory";
  static constexpr protocol::PublisherRole kPublisher = protocol::PublisherRole::kAgents;
};

template <>
struct TopicTraits<RawTrajectory> : TopicTraits<protocol::AgentTrajectory> {};

template <>
struct TopicTraits<protocol::ClockTick> {
  using Wire = wire::Clock_;
  using PubSub = wire::Clock_PubSubType;
  static constexpr const char* kTopic = "rt/flip/clock";
  static constexpr uint16_t kTopicSlot = 1;
  static constexpr const char* kProfile = "flip_clock";
  static constexpr protocol::PublisherRole kPublisher = protocol::PublisherRole::kWorld;
};

template <>
struct TopicTraits<protocol::GroundTruth> {
  using Wire = wire::GroundTruth_;
  using PubSub = wire::GroundTruth_PubSubType;
  static constexpr const char* kTopic = "rt/flip/ground_truth";
  static constexpr uint16_t kTopicSlot = 2;
  static constexpr const char* kProfile = "flip_ground_truth";
  static constexpr protocol::PublisherRole kPublisher = protocol::PublisherRole::kWorld;
};

template <>
struct TopicTraits<protocol::ObstacleMap> {
  using Wire = wire::ObstacleMap_;
  using PubSub = wire::ObstacleMap_PubSubType;
  static constexpr const char* kTopic = "rt/flip/map";
  static constexpr uint16_t kTopicSlot = 3;
  static constexpr const char* kProfile = "flip_map";
  static constexpr protocol::PublisherRole kPublisher = protocol::PublisherRole::kWorld;
};

template <>
struct TopicTraits<protocol::Event> {
  using Wire = wire::Event_;
  using PubSub = wire::Event_PubSubType;
  static constexpr const char* kTopic = "rt/flip/events";
  static constexpr uint16_t kTopicSlot = 4;
  static constexpr const char* kProfile = "flip_events";
  static constexpr protocol::PublisherRole kPublisher = protocol::PublisherRole::kWorld;
};

template <>
struct TopicTraits<protocol::Command> {
  using Wire = wire::Command_;
  using PubSub = wire::Command_PubSubType;
  static constexpr const char* kTopic = "rt/flip/commands";
  static constexpr uint16_t kTopicSlot = 5;
  static constexpr const char* kProfile = "flip_commands";
  static constexpr protocol::PublisherRole kPublisher = protocol::PublisherRole::kWorld;
};

}  // namespace flip::transport::detail
