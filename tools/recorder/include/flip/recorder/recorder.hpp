// The recorder without DDS: takes the run's messages as the node receives them, computes the
// metric rows on the sim clock and writes the run directory's files (docs/runtime.md, Recorder).
#pragma once

#include "flip/common/result.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/protocol/sender_id.hpp"
#include "flip/recorder/goal_tracker.hpp"
#include "flip/recorder/row_writer.hpp"
#include "flip/recorder/run_statistics.hpp"
#include "flip/recorder/sample_metrics.hpp"
#include "flip/recorder/summary.hpp"

#include <Eigen/Core>

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace flip::recorder {

struct RecorderParams {
  // Existing directory the files go to (the launcher's --run-dir).
  std::filesystem::path run_dir;
  // Metric and position rows per sim second; the scenario's recorder.rate_hz.
  double rate_hz = 10.0;
  SampleMetricsParams metrics;
  // m: a normal agent this close to its own goal at the end has reached it (docs/runtime.md).
  double goal_tolerance_m = 0.5;
  // Wall s between file flushes; at most 1 so that a crash loses at most the last second.
  double flush_period_s = 0.5;
  // Wall s between progress.json rewrites (the launcher's status line reads it).
  double progress_period_s = 1.0;
  // Wall s between interim summary.json rewrites; 0 writes it only in finish().
  double summary_period_s = 10.0;
  // Wall s of clock history behind the progress real-time factor.
  double rtf_window_s = 5.0;
  // false: no positions.csv rows (it is the largest file: N lines per row).
  bool write_positions = true;
  // true: a restarted recorder (flip_recorder --resume). It appends to the files in run_dir
  // (cutting a last line a kill left unfinished) and takes up what they hold: the rows' time
  // averages, the trajectories' planning statistics, the events' collision counts and the network
  // counters. Events and commands the world sends again (transient local) are not recorded twice.
  bool resume = false;
  // Agents whose wall clock cannot be compared with the recorder's (another host, clocks not
  // declared synchronized): their trajectories' latencies are unknown, counted, not measured.
  std::vector<bool> wall_clock_unknown;  // by agent id; empty = every agent comparable
};

// Files in run_dir: metrics.csv, positions.csv, planning.csv, network.csv, events.jsonl
// (appended and flushed on the flush period), progress.json, summary.json and agents.csv
// (replaced atomically). Wall times are seconds on one monotonic clock of the caller's.
class Recorder {
 public:
  // goal_center and desired (3 x N, centroid frame): the scenario's goal and formation.
  // Errors: a bad parameter or formation, or a file that cannot be created.
  static Result<std::unique_ptr<Recorder>> create(const RecorderParams& params,
                                                  const Eigen::Vector3d& goal_center,
                                                  const Eigen::Matrix3Xd& desired);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void onClock(const protocol::ClockTick& tick, double wall_s);
  // Writes a metric row (and N position rows) when the sample reaches the next row time.
  void onGroundTruth(const protocol::GroundTruth& sample, double wall_s);
  void onTrajectory(const protocol::AgentTrajectory& trajectory, const protocol::ReceiveInfo& info);
  void onEvent(const protocol::Event& event);
  void onCommand(const protocol::Command& command, double wall_s);
  // Builds the obstacles for the clearance from the map's octree bytes. Errors name the map.
  Status onMap(const protocol::ObstacleMap& map);
  // The recorder's own participant counters (counted once, like each agent's).
  void setOwnNetwork(const protocol::NetworkStats& stats) { own_network_ = stats; }

  // Periodic work: flushes, network.csv rows, progress.json, interim summary.json. Call it at
  // least a few times a wall second. Returns the first file error (the others still run).
  Status tick(double wall_s);
  // The final record: last sample's metrics, agents.csv, summary.json (final), all flushed.
  Status finish(double wall_s);

  // What a resumed recorder took up (one line for its log); empty for a fresh one.
  const std::string& resumeNote() const { return resume_note_; }
  RunSummary summary() const;
  Progress progress(double wall_s) const;
  bool started() const { return started_; }
  double simTime() const { return sim_time_; }  // s, latest clock or ground truth; NaN before
  int rows() const { return series_.rows(); }
  const SampleMetrics& lastRow() const { return last_row_; }
  const GoalTracker& goals() const { return goals_; }
  const PlanningStatistics& planning() const { return planning_; }
  const CollisionCounter& collisions() const { return collisions_; }

 private:
  Recorder(const RecorderParams& params, const Eigen::Vector3d& goal_center,
           const Eigen::Matrix3Xd& desired);
  Status openFiles();
  // recorder_resume.cpp: takes up the record in run_dir's files.
  Status resumeFromFiles();
  void replayEventLine(const std::string& line);
  void replayMetricsRow(const std::vector<double>& f);
  void replayPlanningRow(const std::vector<double>& f);
  // The start record in events.jsonl (once per run): what a restarted recorder needs of the start.
  void recordStart();
  // The first row after a restart: its gap goes into the summary and events.jsonl.
  void recordResumedRow(double sim_time);
  void startAt(double sim_time);
  // Advances simTime(); running observations after the start also extend the time span.
  void observeTime(double sim_time, double wall_s, bool running);
  void writeRow(const protocol::GroundTruth& sample, const SampleMetrics& m, double wall_s);
  void writeNetworkRows();
  Status writeAgentsFile() const;
  Status flushAll();

  RecorderParams params_;
  SampleEvaluator evaluator_;
  GoalTracker goals_;
  PlanningStatistics planning_;
  CollisionCounter collisions_;
  TimeSeriesStats series_;
  std::unique_ptr<RowWriter> metrics_;
  std::unique_ptr<RowWriter> positions_;
  std::unique_ptr<RowWriter> planning_rows_;
  std::unique_ptr<RowWriter> network_rows_;
  std::unique_ptr<RowWriter> events_;

  bool started_ = false;
  double start_sim_ = 0.0;
  double sim_time_;
  double next_row_sim_ = 0.0;
  std::optional<std::pair<double, double>> anchor_;  // (wall, sim) of the first running time
  std::pair<double, double> latest_{0.0, 0.0};       // (wall, sim) of the latest running time
  std::deque<std::pair<double, double>> window_;     // (wall, sim) for the progress RTF
  std::optional<protocol::GroundTruth> last_sample_;
  SampleMetrics last_row_;
  std::optional<SampleMetrics> final_row_;
  uint32_t map_version_ = 0;
  std::optional<protocol::NetworkStats> own_network_;
  std::vector<uint64_t> network_written_;  // per agent: trajectories count at the last row
  uint64_t own_network_written_ = ~uint64_t{0};
  protocol::NetworkStats own_network_before_;  // the recorder's earlier lives (network.csv)
  // What the files held when this recorder resumed: the world sends those again (transient
  // local), and they must not be recorded twice.
  std::set<uint32_t> recorded_events_;    // seq
  std::set<uint32_t> recorded_commands_;  // seq
  std::set<uint32_t> recorded_maps_;      // version
  bool start_recorded_ = false;
  std::optional<double> resumed_after_s_;  // sim time of the last row before this restart
  int restarts_ = 0;
  uint64_t latency_unknown_ = 0;  // trajectories from agents in wall_clock_unknown
  double gap_s_ = 0.0;
  std::string resume_note_;
  double ground_truth_gap_s_ = 0.0;    // sim s of ground-truth gaps this recorder saw
  double latest_wall_s_ = -1e300;      // the newest wall time of any call
  double time_heard_wall_s_ = -1e300;  // wall time of the last clock tick or ground truth
  double last_flush_s_ = -1.0;
  double last_progress_s_ = -1.0;
  double last_summary_s_ = -1.0;
};

}  // namespace flip::recorder
