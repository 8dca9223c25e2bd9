// JSON text of summary.json and progress.json (nlohmann::json writes NaN and infinity as null).
#include "flip/recorder/summary.hpp"

#include <nlohmann/json.hpp>

namespace flip::recorder {

std::string toJson(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["final"] = s.final;
  j["agents"] = s.agents;
  j["normal_agents"] = s.normal_agents;
  j["agents_reached_goal"] = s.agents_reached_goal;
  j["collisions_obstacle"] = s.collisions_obstacle;
  j["collisions_agent"] = s.collisions_agent;
  j["e_dist_mean"] = s.e_dist_mean;
  j["e_dist_normal_mean"] = s.e_dist_normal_mean;
  j["e_dist_final"] = s.e_dist_final;
  j["e_dist_normal_final"] = s.e_dist_normal_final;
  j["laplacian_mean"] = s.laplacian_mean;
  j["min_agent_distance_m"] = s.min_agent_distance_m;
  j["min_obstacle_clearance_m"] = s.min_obstacle_clearance_m;
  j["t_plan_mean_ms"] = s.t_plan_mean_ms;
  j["t_plan_std_ms"] = s.t_plan_std_ms;
  j["plans"] = s.plans;
  j["plan_failures"] = s.plan_failures;
  j["message_age_mean_s"] = s.message_age_mean_s;
  j["latency_p50_ms"] = s.latency_p50_ms;
  j["latency_p99_ms"] = s.latency_p99_ms;
  j["latency_unknown_samples"] = s.latency_unknown_samples;
  j["messages_dropped"] = s.messages_dropped;
  j["messages_delayed"] = s.messages_delayed;
  j["samples_rejected"] = s.samples_rejected;
  j["network_processes"] = s.network_processes;
  j["sim_duration_s"] = s.sim_duration_s;
  j["wall_duration_s"] = s.wall_duration_s;
  j["real_time_factor"] = s.real_time_factor;
  j["processes_crashed"] = s.processes_crashed;
  j["rows"] = s.rows;
  j["recorder_restarts"] = s.recorder_restarts;
  j["recorder_gap_s"] = s.recorder_gap_s;
  j["ground_truth_gap_s"] = s.ground_truth_gap_s;
  return j.dump(2) + "\n";
}

std::string toJson(const Progress& p) {
  nlohmann::ordered_json j;
  j["started"] = p.started;
  j["sim_time_s"] = p.sim_time_s;
  j["real_time_factor"] = p.real_time_factor;
  j["e_dist"] = p.e_dist;
  j["e_dist_normal"] = p.e_dist_normal;
  j["collisions"] = p.collisions;
  j["agents"] = p.agents;
  j["normal_agents"] = p.normal_agents;
  j["wall_s"] = p.wall_s;
  return j.dump() + "\n";
}

}  // namespace flip::recorder
