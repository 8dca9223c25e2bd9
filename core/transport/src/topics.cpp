// topicName<T>() from the topic traits.
#include "flip/transport/topics.hpp"

#include "topic_traits.hpp"

namespace flip::transport {

template <typename T>
const char* topicName() {
  return detail::TopicTraits<T>::kTopic;
}

template const char* topicName<protocol::AgentTrajectory>();
template const char* topicName<protocol::ClockTick>();
template const char* topicName<protocol::GroundTruth>();
template const char* topicName<protocol::ObstacleMap>();
template const char* topicName<protocol::Event>();
template const char* topicName<protocol::Command>();

namespace {
template <typename T>
TopicInfo infoOf() {
  return {detail::TopicTraits<T>::kTopic, detail::TopicTraits<T>::kPublisher};
}
}  // namespace

std::vector<TopicInfo> runtimeTopics() {
  return {infoOf<protocol::AgentTrajectory>(), infoOf<protocol::ClockTick>(),
          infoOf<protocol::GroundTruth>(),     infoOf<protocol::ObstacleMap>(),
          infoOf<protocol::Event>(),           infoOf<protocol::Command>()};
}

}  // namespace flip::transport
