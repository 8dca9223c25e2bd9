// summary.json and progress.json of a run (docs/processes.md section 3): the plain structs and
// their JSON text. Non-finite numbers become null (shown as "-" by the launcher).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace flip::recorder {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// Time averages are over the metric rows after the start; "final" values come from the last
// ground-truth sample.
struct RunSummary {
  bool final = false;             // false while the run goes on (an interim rewrite)
  int agents = 0;                 // N, the scenario's agent count
  int normal_agents = 0;          // in the last sample: neither abnormal nor down
  int agents_reached_goal = 0;    // normal agents within the tolerance of their goal at the end
  int collisions_obstacle = 0;    // collision start events with an obstacle
  int collisions_agent = 0;       // collision start events between two agents
  double e_dist_mean = kNoValue;  // m, mean e_dist over all agents
  double e_dist_normal_mean = kNoValue;        // m, mean e_dist over the normal agents
  double e_dist_final = kNoValue;              // m, e_dist over all agents in the last sample
  double e_dist_normal_final = kNoValue;       // m, over the normal agents in the last sample
  double laplacian_mean = kNoValue;            // mean normalized-Laplacian distance
  double min_agent_distance_m = kNoValue;      // smallest centre distance in any row
  double min_obstacle_clearance_m = kNoValue;  // smallest surface clearance in any row
  double t_plan_mean_ms = kNoValue;            // ms, over every replan after the start
  double t_plan_std_ms = kNoValue;
  uint64_t plans = 0;          // replans reported after the start (holds at the goal excluded)
  uint64_t plan_failures = 0;  // of those, with an unusable result (planning::isUsable)
  double message_age_mean_s = kNoValue;  // sim s, recorder clock minus trajectory stamp
  double latency_p50_ms = kNoValue;      // wall ms, trajectory publish to receive
  double latency_p99_ms = kNoValue;
  // Trajectories whose latency is unknown: sent from another host whose clock is not declared
  // synchronized with the recorder's (network.clocks_synchronized).
  uint64_t latency_unknown_samples = 0;
  uint64_t messages_dropped = 0;       // emulated drops + validation rejections, over processes
  uint64_t messages_delayed = 0;       // datagrams delayed by the emulated latency, over processes
  uint64_t samples_rejected = 0;       // validation rejections alone, over processes
  int network_processes = 0;           // processes whose counters are in the three sums above
  double sim_duration_s = 0.0;         // sim s from the start to the last sample
  double wall_duration_s = 0.0;        // wall s over the same span
  double real_time_factor = kNoValue;  // sim_duration_s / wall_duration_s
  int processes_crashed = 0;           // always 0 here; the launcher sets it
  int rows = 0;                        // metric rows after the start
  int recorder_restarts = 0;           // restarted recorders that took up this record
  // Sim s between the last row before and the first row after each restart, summed (rows are
  // otherwise 1 / recorder.rate_hz apart): the span the record has no rows for.
  double recorder_gap_s = 0.0;
  // Sim s between consecutive ground-truth samples more than 1 s apart, summed: a world restart
  // (the swarm flew on without anyone checking it), or a very long loss burst.
  double ground_truth_gap_s = 0.0;
};

// One JSON object, keys in the order of the struct, two-space indent, a final newline.
std::string toJson(const RunSummary& summary);

struct Progress {
  bool started = false;
  double sim_time_s = 0.0;
  double real_time_factor = kNoValue;  // over the last few wall seconds
  double e_dist = kNoValue;            // latest row, all agents
  double e_dist_normal = kNoValue;     // latest row, normal agents
  int collisions = 0;                  // obstacle + agent collision starts so far
  int agents = 0;                      // in the latest sample
  int normal_agents = 0;
  double wall_s = 0.0;  // wall s since the start
};

std::string toJson(const Progress& progress);

}  // namespace flip::recorder
