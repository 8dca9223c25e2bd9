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

#include "flip/transport/messages.hpp"
#include "flip/transport/raw_trajectory.hpp"
#include "flip/transport/validation.hpp"

namespace flip::transport::detail {

namespace wire = flip_msgs::msg::dds_;

struct DecodeContext {
  const ValidationParams& params;
  SenderId sender;
  double receiver_now;  // s, sim clock; NaN = unknown
};

void encode(const NetworkStats& in, wire::NetworkStats_& out);
void encode(const AgentTrajectory& in, wire::Trajectory_& out);
void encode(const RawTrajectory& in, wire::Trajectory_& out);
void encode(const ClockTick& in, wire::Clock_& out);
void encode(const GroundTruth& in, wire::GroundTruth_& out);
void encode(const ObstacleMap& in, wire::ObstacleMap_& out);
void encode(const Event& in, wire::Event_& out);
void encode(const Command& in, wire::Command_& out);

// kOk and `out` filled, or the reason the sample is invalid (`out` is then unspecified).
SampleCheck decode(const wire::Trajectory_& in, const DecodeContext& ctx, AgentTrajectory& out);
SampleCheck decode(const wire::Clock_& in, const DecodeContext& ctx, ClockTick& out);
SampleCheck decode(const wire::GroundTruth_& in, const DecodeContext& ctx, GroundTruth& out);
SampleCheck decode(const wire::ObstacleMap_& in, const DecodeContext& ctx, ObstacleMap& out);
SampleCheck decode(const wire::Event_& in, const DecodeContext& ctx, Event& out);
SampleCheck decode(const wire::Command_& in, const DecodeContext& ctx, Command& out);

// The sequence number that must grow per writer.
inline uint64_t sequenceOf(const AgentTrajectory& m) { return m.seq; }
inline uint64_t sequenceOf(const ClockTick& m) { return m.tick; }
inline uint64_t sequenceOf(const GroundTruth& m) { return m.tick; }
inline uint64_t sequenceOf(const ObstacleMap& m) { return m.version; }
inline uint64_t sequenceOf(const Event& m) { return m.seq; }
inline uint64_t sequenceOf(const Command& m) { return m.seq; }

}  // namespace flip::transport::detail
