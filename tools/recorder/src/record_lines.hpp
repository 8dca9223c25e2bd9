// Private to the recorder: the header and the text of each line of its files.
#pragma once

#include "flip/protocol/messages.hpp"
#include "flip/recorder/run_statistics.hpp"
#include "flip/recorder/sample_metrics.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>

namespace flip::recorder::detail {

extern const char* const kMetricsHeader;
std::string metricsLine(const SampleMetrics& m, double wall_s, const CollisionCounter& collisions,
                        const Eigen::Vector3d& goal_center);

extern const char* const kPositionsHeader;
std::string positionLine(double sim_time, const protocol::AgentState& agent);

extern const char* const kPlanningHeader;
std::string planningLine(double sim_time, const protocol::AgentTrajectory& trajectory,
                         const TrajectoryReceipt& receipt);

extern const char* const kNetworkHeader;
std::string networkLine(double sim_time, uint32_t participant, const protocol::NetworkStats& s);

// events.jsonl lines (one JSON object each, "type" first).
std::string eventJson(const protocol::Event& event, bool counted_start);
std::string commandJson(const protocol::Command& command, const char* outcome);
std::string mapJson(const protocol::ObstacleMap& map);
// The recorder's own records ("type": "recorder"): the start (sim time and the (wall, sim) anchor
// of the wall times) and the first row after a restart.
std::string startJson(double start_sim, double anchor_wall_s, double anchor_sim);
std::string restartedJson(int restart);
std::string resumedJson(double last_row_before_s, double first_row_after_s);
// eventJson's "kind" back to the event kind.
std::optional<protocol::EventKind> eventKindFromName(std::string_view name);

extern const char* const kAgentsHeader;

}  // namespace flip::recorder::detail
