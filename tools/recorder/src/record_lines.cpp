// Text of the recorder's CSV rows and JSON lines; column names are the file headers below.
#include "record_lines.hpp"

#include "flip/recorder/row_writer.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace flip::recorder::detail {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

// nlohmann writes NaN as null; keep times readable.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

const char* eventName(protocol::EventKind kind) {
  switch (kind) {
    case protocol::EventKind::kCollisionObstacle:
      return "collision_obstacle";
    case protocol::EventKind::kCollisionAgent:
      return "collision_agent";
    case protocol::EventKind::kFaultStart:
      return "fault_start";
    case protocol::EventKind::kFaultEnd:
      return "fault_end";
    case protocol::EventKind::kAgentUp:
      return "agent_up";
    case protocol::EventKind::kAgentDown:
      return "agent_down";
  }
  return "unknown";
}

const char* commandName(protocol::CommandKind kind) {
  switch (kind) {
    case protocol::CommandKind::kStart:
      return "start";
    case protocol::CommandKind::kGoalChange:
      return "goal_change";
    case protocol::CommandKind::kFormationChange:
      return "formation_change";
    case protocol::CommandKind::kFault:
      return "fault";
    case protocol::CommandKind::kStop:
      return "stop";
  }
  return "unknown";
}

nlohmann::json agentOrNull(uint32_t id) {
  return id == protocol::kNoAgent ? nlohmann::json() : nlohmann::json(id);
}

}  // namespace

const char* const kMetricsHeader =
    "sim_time_s,wall_s,status,agents,normal_agents,abnormal_agents,down_agents,colliding_agents,"
    "e_dist,e_dist_normal,laplacian,min_agent_distance_m,closest_first,closest_second,"
    "min_obstacle_clearance_m,min_clearance_agent,collisions_obstacle,collisions_agent,"
    "goal_x,goal_y,goal_z";

std::string metricsLine(const SampleMetrics& m, double wall_s, const CollisionCounter& collisions,
                        const Eigen::Vector3d& goal_center) {
  CsvLine line;
  line.add(m.sim_time).add(wall_s).add(toString(m.status)).add(m.agents).add(m.normal_agents);
  line.add(m.abnormal_agents).add(m.down_agents).add(m.colliding_agents);
  line.add(m.e_dist.value).add(m.e_dist_normal.value).add(m.laplacian);
  line.add(m.min_agent_distance_m).add(m.closest_first).add(m.closest_second);
  line.add(m.min_obstacle_clearance_m).add(m.min_clearance_agent);
  line.add(collisions.obstacleCollisions()).add(collisions.agentCollisions());
  line.add(goal_center.x()).add(goal_center.y()).add(goal_center.z());
  return line.str();
}

const char* const kPositionsHeader = "sim_time_s,agent,x,y,z,vx,vy,vz,flags";

std::string positionLine(double sim_time, const protocol::AgentState& a) {
  CsvLine line;
  line.add(sim_time).add(a.id);
  for (int k = 0; k < 3; ++k) line.add(a.position[k]);
  for (int k = 0; k < 3; ++k) line.add(a.velocity[k]);
  line.add(static_cast<int>(a.flags));
  return line.str();
}

const char* const kPlanningHeader =
    "sim_time_s,agent,seq,stamp_s,start_time_s,pieces,duration_s,status,iterations,plan_ms,"
    "ofps_ms,inliers,neighbours,age_s,latency_ms,after_start";

std::string planningLine(double sim_time, const protocol::AgentTrajectory& t,
                         const TrajectoryReceipt& receipt) {
  CsvLine line;
  line.add(sim_time).add(t.agent_id).add(t.seq).add(t.stamp).add(t.trajectory.startTime());
  line.add(t.trajectory.pieceCount()).add(t.trajectory.duration());
  line.add(static_cast<int>(t.planner.status)).add(t.planner.iterations);
  line.add(t.planner.plan_time_ms).add(t.planner.ofps_time_ms);
  line.add(t.planner.inliers).add(t.planner.neighbours);
  line.add(receipt.age_s).add(receipt.latency_ms).add(receipt.after_start ? 1 : 0);
  return line.str();
}

const char* const kNetworkHeader =
    "sim_time_s,participant,datagrams_received,datagrams_dropped,datagrams_delayed,"
    "delay_mean_ms,samples_accepted,samples_rejected";

std::string networkLine(double sim_time, uint32_t participant, const protocol::NetworkStats& s) {
  CsvLine line;
  line.add(sim_time).add(participant).add(s.datagrams_received).add(s.datagrams_dropped);
  line.add(s.datagrams_delayed).add(s.delay_mean_ms).add(s.samples_accepted);
  line.add(s.samples_rejected);
  return line.str();
}

std::string eventJson(const protocol::Event& e, bool counted_start) {
  nlohmann::ordered_json j;
  j["type"] = "event";
  j["kind"] = eventName(e.kind);
  j["seq"] = e.seq;
  j["sim_time"] = num(e.sim_time);
  j["end_time"] = num(e.end_time);
  j["agent"] = e.agent_id;
  j["other"] = agentOrNull(e.other_id);
  if (e.fault != protocol::FaultKind::kNone) j["fault"] = protocol::toString(e.fault);
  j["position"] = vec(e.position);
  j["value"] = num(e.value);
  j["counted_start"] = counted_start;
  if (!e.detail.empty()) j["detail"] = e.detail;
  return j.dump();
}

std::string commandJson(const protocol::Command& c, const char* outcome) {
  nlohmann::ordered_json j;
  j["type"] = "command";
  j["kind"] = commandName(c.kind);
  j["seq"] = c.seq;
  j["sim_time"] = num(c.sim_time);
  j["target"] = agentOrNull(c.target);
  if (c.kind == protocol::CommandKind::kGoalChange) j["goal"] = vec(c.goal);
  if (c.kind == protocol::CommandKind::kFormationChange) j["formation_points"] = c.formation.size();
  if (c.kind == protocol::CommandKind::kFault) {
    const protocol::Fault& f = c.fault;
    j["fault"] = protocol::toString(f.kind);
    j["fault_duration"] = num(f.duration_s);
    if (f.kind == protocol::FaultKind::kDrift) j["drift_velocity_mps"] = vec(f.drift_velocity_mps);
    if (f.kind == protocol::FaultKind::kWander) {
      j["wander_speed_mps"] = num(f.wander_speed_mps);
      j["wander_radius_m"] = num(f.wander_radius_m);
      j["wander_seed"] = f.wander_seed;
    }
  }
  j["outcome"] = outcome;
  return j.dump();
}

std::string mapJson(const protocol::ObstacleMap& map) {
  nlohmann::ordered_json j;
  j["type"] = "map";
  j["version"] = map.version;
  j["seed"] = map.seed;
  j["resolution"] = map.resolution;
  j["bounds_min"] = vec(map.bounds_min);
  j["bounds_max"] = vec(map.bounds_max);
  j["source"] = map.source;
  j["bytes"] = map.octomap_binary.size();
  return j.dump();
}

std::string startJson(double start_sim, double anchor_wall_s, double anchor_sim) {
  nlohmann::ordered_json j;
  j["type"] = "recorder";
  j["record"] = "start";
  j["sim_time"] = num(start_sim);
  j["anchor_wall_s"] = num(anchor_wall_s);
  j["anchor_sim_time"] = num(anchor_sim);
  return j.dump();
}

std::string restartedJson(int restart) {
  nlohmann::ordered_json j;
  j["type"] = "recorder";
  j["record"] = "restarted";
  j["restart"] = restart;
  return j.dump();
}

std::string resumedJson(double last_row_before_s, double first_row_after_s) {
  nlohmann::ordered_json j;
  j["type"] = "recorder";
  j["record"] = "resumed";
  j["last_row_before_s"] = num(last_row_before_s);
  j["first_row_after_s"] = num(first_row_after_s);
  return j.dump();
}

std::optional<protocol::EventKind> eventKindFromName(std::string_view name) {
  for (protocol::EventKind kind :
       {protocol::EventKind::kCollisionObstacle, protocol::EventKind::kCollisionAgent,
        protocol::EventKind::kFaultStart, protocol::EventKind::kFaultEnd,
        protocol::EventKind::kAgentUp, protocol::EventKind::kAgentDown}) {
    if (name == eventName(kind)) return kind;
  }
  return std::nullopt;
}

const char* const kAgentsHeader =
    "agent,trajectories,plans,plan_failures,plan_mean_ms,plan_std_ms,ofps_mean_ms,age_mean_s,"
    "latency_mean_ms,last_status,final_x,final_y,final_z,flags,goal_distance_m,reached_goal,"
    "datagrams_received,datagrams_dropped,datagrams_delayed,samples_rejected";

}  // namespace flip::recorder::detail
