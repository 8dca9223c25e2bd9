// Message <-> core conversions. Coefficients travel as the row-major (6M x 3) matrix: element
// (6i+k, axis) at 18 i + 3 k + axis, ascending powers, exactly as planning::Trajectory holds them.
#include "codec.hpp"

namespace flip::transport::detail {
namespace {

std::array<double, 3> toArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d toVector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

protocol::NetworkStats decodeStats(const wire::NetworkStats_& in) {
  protocol::NetworkStats out;
  out.datagrams_received = in.datagrams_received();
  out.datagrams_dropped = in.datagrams_dropped();
  out.datagrams_delayed = in.datagrams_delayed();
  out.delay_mean_ms = in.delay_mean_ms();
  out.samples_accepted = in.samples_accepted();
  out.samples_rejected = in.samples_rejected();
  return out;
}

}  // namespace

void encode(const protocol::NetworkStats& in, wire::NetworkStats_& out) {
  out.datagrams_received(in.datagrams_received);
  out.datagrams_dropped(in.datagrams_dropped);
  out.datagrams_delayed(in.datagrams_delayed);
  out.delay_mean_ms(in.delay_mean_ms);
  out.samples_accepted(in.samples_accepted);
  out.samples_rejected(in.samples_rejected);
}

void encode(const protocol::AgentTrajectory& in, wire::Trajectory_& out) {
  out.agent_id(in.agent_id);
  out.seq(in.seq);
  out.stamp(in.stamp);
  out.wall_stamp_ns(in.wall_stamp_ns);
  const planning::Trajectory& traj = in.trajectory;
  out.start_time(traj.startTime());
  out.durations().assign(traj.durations().data(),
                         traj.durations().data() + traj.durations().size());
  const planning::Coefficients& c = traj.coeffs();
  std::vector<double>& flat = out.coefficients();
  flat.resize(static_cast<size_t>(c.rows()) * 3);
  for (Eigen::Index r = 0; r < c.rows(); ++r) {
    for (int a = 0; a < 3; ++a) {
      flat[static_cast<size_t>(r) * 3 + a] = c(r, a);
    }
  }
  out.plan_status(in.planner.status);
  out.iterations(in.planner.iterations);
  out.plan_time_ms(in.planner.plan_time_ms);
  out.ofps_time_ms(in.planner.ofps_time_ms);
  out.inliers(in.planner.inliers);
  out.neighbours(in.planner.neighbours);
  encode(in.network, out.network());
}

void encode(const RawTrajectory& in, wire::Trajectory_& out) {
  out.agent_id(in.agent_id);
  out.seq(in.seq);
  out.stamp(in.stamp);
  out.start_time(in.start_time);
  out.durations(in.durations);
  out.coefficients(in.coefficients);
  out.plan_time_ms(in.plan_time_ms);
}

protocol::SampleCheck decode(const wire::Trajectory_& in, const DecodeContext& ctx,
                             protocol::AgentTrajectory& out) {
  if (in.agent_id() != ctx.sender.index) {
    return protocol::SampleCheck::kKeyMismatch;
  }
  const size_t pieces = in.durations().size();
  const protocol::SampleCheck shape =
      protocol::checkTrajectoryShape(pieces, in.coefficients().size(), ctx.params);
  if (shape != protocol::SampleCheck::kOk) {
    return shape;
  }
  Eigen::VectorXd durations =
      Eigen::Map<const Eigen::VectorXd>(in.durations().data(), static_cast<Eigen::Index>(pieces));
  planning::Coefficients coeffs(static_cast<Eigen::Index>(pieces) * 6, 3);
  const std::vector<double>& flat = in.coefficients();
  for (Eigen::Index r = 0; r < coeffs.rows(); ++r) {
    for (int a = 0; a < 3; ++a) {
      coeffs(r, a) = flat[static_cast<size_t>(r) * 3 + a];
    }
  }
  out.agent_id = in.agent_id();
  out.seq = in.seq();
  out.stamp = in.stamp();
  out.wall_stamp_ns = in.wall_stamp_ns();
  out.trajectory = planning::Trajectory(in.start_time(), std::move(durations), std::move(coeffs));
  out.planner.status = in.plan_status();
  out.planner.iterations = in.iterations();
  out.planner.plan_time_ms = in.plan_time_ms();
  out.planner.ofps_time_ms = in.ofps_time_ms();
  out.planner.inliers = in.inliers();
  out.planner.neighbours = in.neighbours();
  out.network = decodeStats(in.network());
  return protocol::checkTrajectory(out, ctx.sender, ctx.receiver_now, ctx.params);
}

void encode(const protocol::ClockTick& in, wire::Clock_& out) {
  out.sim_time(in.sim_time);
  out.tick(in.tick);
  out.step(in.step);
  out.rate(in.rate);
  out.running(in.running);
  out.lockstep(in.lockstep);
  out.wall_stamp_ns(in.wall_stamp_ns);
}

protocol::SampleCheck decode(const wire::Clock_& in, const DecodeContext& ctx,
                             protocol::ClockTick& out) {
  out.sim_time = in.sim_time();
  out.tick = in.tick();
  out.step = in.step();
  out.rate = in.rate();
  out.running = in.running();
  out.lockstep = in.lockstep();
  out.wall_stamp_ns = in.wall_stamp_ns();
  return protocol::checkClock(out, ctx.params);
}

void encode(const protocol::GroundTruth& in, wire::GroundTruth_& out) {
  out.sim_time(in.sim_time);
  out.tick(in.tick);
  out.wall_stamp_ns(in.wall_stamp_ns);
  out.agents().resize(in.agents.size());
  for (size_t i = 0; i < in.agents.size(); ++i) {
    wire::AgentState_& a = out.agents()[i];
    a.id(in.agents[i].id);
    a.position(toArray(in.agents[i].position));
    a.velocity(toArray(in.agents[i].velocity));
    a.flags(in.agents[i].flags);
  }
}

protocol::SampleCheck decode(const wire::GroundTruth_& in, const DecodeContext& ctx,
                             protocol::GroundTruth& out) {
  if (in.agents().size() > ctx.params.max_agents) {
    return protocol::SampleCheck::kOversized;
  }
  out.sim_time = in.sim_time();
  out.tick = in.tick();
  out.wall_stamp_ns = in.wall_stamp_ns();
  out.agents.resize(in.agents().size());
  for (size_t i = 0; i < out.agents.size(); ++i) {
    const wire::AgentState_& a = in.agents()[i];
    out.agents[i] =
        protocol::AgentState{a.id(), toVector(a.position()), toVector(a.velocity()), a.flags()};
  }
  return protocol::checkGroundTruth(out, ctx.params);
}

void encode(const protocol::ObstacleMap& in, wire::ObstacleMap_& out) {
  out.version(in.version);
  out.seed(in.seed);
  out.resolution(in.resolution);
  out.bounds_min(toArray(in.bounds_min));
  out.bounds_max(toArray(in.bounds_max));
  out.source(in.source);
  out.wall_stamp_ns(in.wall_stamp_ns);
  out.octomap_binary(in.octomap_binary);
}

protocol::SampleCheck decode(const wire::ObstacleMap_& in, const DecodeContext& ctx,
                             protocol::ObstacleMap& out) {
  if (in.octomap_binary().size() > ctx.params.max_map_bytes ||
      in.source().size() > ctx.params.max_text) {
    return protocol::SampleCheck::kOversized;
  }
  out.version = in.version();
  out.seed = in.seed();
  out.resolution = in.resolution();
  out.bounds_min = toVector(in.bounds_min());
  out.bounds_max = toVector(in.bounds_max());
  out.source = in.source();
  out.wall_stamp_ns = in.wall_stamp_ns();
  out.octomap_binary = in.octomap_binary();
  return protocol::checkObstacleMap(out, ctx.params);
}

void encode(const protocol::Event& in, wire::Event_& out) {
  out.seq(in.seq);
  out.kind(static_cast<uint8_t>(in.kind));
  out.sim_time(in.sim_time);
  out.end_time(in.end_time);
  out.agent_id(in.agent_id);
  out.other_id(in.other_id);
  out.fault_kind(static_cast<uint8_t>(in.fault));
  out.position(toArray(in.position));
  out.value(in.value);
  out.wall_stamp_ns(in.wall_stamp_ns);
  out.detail(in.detail);
}

protocol::SampleCheck decode(const wire::Event_& in, const DecodeContext& ctx,
                             protocol::Event& out) {
  if (in.detail().size() > ctx.params.max_text) {
    return protocol::SampleCheck::kOversized;
  }
  out.seq = in.seq();
  out.kind = static_cast<protocol::EventKind>(in.kind());
  out.sim_time = in.sim_time();
  out.end_time = in.end_time();
  out.agent_id = in.agent_id();
  out.other_id = in.other_id();
  out.fault = static_cast<protocol::FaultKind>(in.fault_kind());
  out.position = toVector(in.position());
  out.value = in.value();
  out.wall_stamp_ns = in.wall_stamp_ns();
  out.detail = in.detail();
  return protocol::checkEvent(out, ctx.params);
}

void encode(const protocol::Command& in, wire::Command_& out) {
  out.seq(in.seq);
  out.kind(static_cast<uint8_t>(in.kind));
  out.sim_time(in.sim_time);
  out.target(in.target);
  out.goal(toArray(in.goal));
  out.formation().resize(in.formation.size() * 3);
  for (size_t i = 0; i < in.formation.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      out.formation()[i * 3 + a] = in.formation[i][a];
    }
  }
  wire::Fault_& fault = out.fault();
  fault.kind(static_cast<uint8_t>(in.fault.kind));
  fault.duration_s(in.fault.duration_s);
  fault.drift_velocity_mps(toArray(in.fault.drift_velocity_mps));
  fault.wander_speed_mps(in.fault.wander_speed_mps);
  fault.wander_radius_m(in.fault.wander_radius_m);
  fault.wander_seed(in.fault.wander_seed);
  out.wall_stamp_ns(in.wall_stamp_ns);
}

protocol::SampleCheck decode(const wire::Command_& in, const DecodeContext& ctx,
                             protocol::Command& out) {
  const size_t values = in.formation().size();
  if (values / 3 > ctx.params.max_agents) {
    return protocol::SampleCheck::kOversized;
  }
  if (values % 3 != 0) {
    return protocol::SampleCheck::kBadSize;
  }
  out.seq = in.seq();
  out.kind = static_cast<protocol::CommandKind>(in.kind());
  out.sim_time = in.sim_time();
  out.target = in.target();
  out.goal = toVector(in.goal());
  out.formation.resize(values / 3);
  for (size_t i = 0; i < out.formation.size(); ++i) {
    out.formation[i] = {in.formation()[i * 3], in.formation()[i * 3 + 1],
                        in.formation()[i * 3 + 2]};
  }
  const wire::Fault_& fault = in.fault();
  out.fault.kind = static_cast<protocol::FaultKind>(fault.kind());
  out.fault.duration_s = fault.duration_s();
  out.fault.drift_velocity_mps = toVector(fault.drift_velocity_mps());
  out.fault.wander_speed_mps = fault.wander_speed_mps();
  out.fault.wander_radius_m = fault.wander_radius_m();
  out.fault.wander_seed = fault.wander_seed();
  out.wall_stamp_ns = in.wall_stamp_ns();
  return protocol::checkCommand(out, ctx.params);
}

}  // namespace flip::transport::detail
