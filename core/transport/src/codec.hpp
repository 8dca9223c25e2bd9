// Conversion between the generated flip_msgs types and the core message types. Decoding checks
// shapes before copying anything, then runs the content checks of validation.hpp.
#pragma once

#include <flip_msgs/ClockPubSubTypes.h>
#include <flip_msgs/CommandPubSubTypes.h>
#include <flip_msgs/EventPubSubTypes.h>
#include <flip_msgs/GroundTruthPubSubTypes.h>
#include <flip_msgs/ObstacleMapPubSubTypes.h>
#include <flip_msgs/TrajectoryPubSubTypes.h>

#include <cstdint>

#include "flip/protocol/messages.hpp"
#include "flip/protocol/validation.hpp"
#include "flip/transport/raw_trajectory.hpp"

namespace flip::transport::detail {

namespace wire = flip_msgs::msg::dds_;

struct DecodeContext {
  const protocol::ValidationParams& params;
  protocol::SenderId sender;
  double receiver_now;  // s, sim clock; NaN = unknown
};

void encode(const protocol::NetworkStats& in, wire::NetworkStats_& out);
void encode(const protocol::AgentTrajectory& in, wire::Trajectory_& out);
void encode(const RawTrajectory& in, wire::Trajectory_& out);
void encode(const protocol::ClockTick& in, wire::Clock_& out);
void encode(const protocol::GroundTruth& in, wire::GroundTruth_& out);
void encode(const protocol::ObstacleMap& in, wire::ObstacleMap_& out);
void encode(const protocol::Event& in, wire::Event_& out);
void encode(const protocol::Command& in, wire::Command_& out);

// kOk and `out` filled, or the reason the sample is invalid (`out` is then unspecified).
protocol::SampleCheck decode(const wire::Trajectory_& in, const DecodeContext& ctx,
                             protocol::AgentTrajectory& out);
protocol::SampleCheck decode(const wire::Clock_& in, const DecodeContext& ctx,
                             protocol::ClockTick& out);
protocol::SampleCheck decode(const wire::GroundTruth_& in, const DecodeContext& ctx,
                             protocol::GroundTruth& out);
protocol::SampleCheck decode(const wire::ObstacleMap_& in, const DecodeContext& ctx,
                             protocol::ObstacleMap& out);
protocol::SampleCheck decode(const wire::Event_& in, const DecodeContext& ctx,
                             protocol::Event& out);
protocol::SampleCheck decode(const wire::Command_& in, const DecodeContext& ctx,
                             protocol::Command& out);

// The sequence number that must grow per writer.
inline uint64_t sequenceOf(const protocol::AgentTrajectory& m) { return m.seq; }
inline uint64_t sequenceOf(const protocol::ClockTick& m) { return m.tick; }
inline uint64_t sequenceOf(const protocol::GroundTruth& m) { return m.tick; }
inline uint64_t sequenceOf(const protocol::ObstacleMap& m) { return m.version; }
inline uint64_t sequenceOf(const protocol::Event& m) { return m.seq; }
inline uint64_t sequenceOf(const protocol::Command& m) { return m.seq; }

}  // namespace flip::transport::detail
