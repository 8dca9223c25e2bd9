// The recorder's message handling: start detection, sim/wall time spans, metric rows on the sim
// clock, trajectories into the planning statistics, events, commands and the map.
#include "flip/recorder/recorder.hpp"

#include "record_lines.hpp"

#include "flip/world/map_io.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

namespace flip::recorder {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Row times are compared with this slack (s), so a tick at 0.1 - 1e-12 still makes the row.
constexpr double kTimeSlack = 1e-9;
// Wall s since the last clock sample or ground truth within which the recorder's sim time is
// current (ground truth comes every tick, clock samples 10 times a sim second by default).
constexpr double kClockFreshS = 1.0;
// Sim s between two ground-truth samples that count as a gap (a world restart): samples come
// every tick, and even 50 % loss leaves no second without one.
constexpr double kGroundTruthGapS = 1.0;
}  // namespace

Result<std::unique_ptr<Recorder>> Recorder::create(const RecorderParams& params,
                                                   const Eigen::Vector3d& goal_center,
                                                   const Eigen::Matrix3Xd& desired) {
  if (!(params.rate_hz > 0.0) || !std::isfinite(params.rate_hz)) {
    return Error{"recorder: rate_hz: expected a finite number > 0"};
  }
  if (!(params.flush_period_s > 0.0 && params.flush_period_s <= 1.0)) {
    return Error{"recorder: flush_period_s: expected a number in (0, 1]"};
  }
  if (desired.cols() < 1 || !desired.allFinite() || !goal_center.allFinite()) {
    return Error{"recorder: desired formation and goal must be finite, with at least one agent"};
  }
  std::unique_ptr<Recorder> r(new Recorder(params, goal_center, desired));
  if (!r->evaluator_.setDesired(desired)) return Error{"recorder: unusable desired formation"};
  const Status opened = r->openFiles();
  if (!opened) return opened.error();
  if (params.resume) {
    const Status resumed = r->resumeFromFiles();
    if (!resumed) return resumed.error();
  }
  return r;
}

Recorder::Recorder(const RecorderParams& params, const Eigen::Vector3d& goal_center,
                   const Eigen::Matrix3Xd& desired)
    : params_(params),
      evaluator_(params.metrics),
      goals_(goal_center, desired),
      planning_(static_cast<int>(desired.cols())),
      sim_time_(kNaN),
      network_written_(static_cast<size_t>(desired.cols()), 0) {}

Recorder::~Recorder() = default;

void Recorder::startAt(double sim_time) {
  if (started_) return;
  started_ = true;
  start_sim_ = sim_time;
  next_row_sim_ = sim_time;
}

void Recorder::observeTime(double sim_time, double wall_s, bool running) {
  if (!std::isfinite(sim_time)) return;
  latest_wall_s_ = std::max(latest_wall_s_, wall_s);
  time_heard_wall_s_ = wall_s;
  if (!std::isnan(sim_time_) && sim_time < sim_time_) return;
  sim_time_ = sim_time;
  if (!started_ || !running) return;
  if (!anchor_) {
    anchor_ = std::make_pair(wall_s, sim_time);
    recordStart();
  }
  latest_ = {wall_s, sim_time};
  if (window_.empty() || wall_s - window_.back().first >= 0.1) {
    window_.emplace_back(wall_s, sim_time);
  }
  while (window_.size() > 2 && wall_s - window_.front().first > params_.rtf_window_s) {
    window_.pop_front();
  }
}

void Recorder::onClock(const protocol::ClockTick& tick, double wall_s) {
  if (tick.running) startAt(std::max(0.0, tick.sim_time - tick.step));
  observeTime(tick.sim_time, wall_s, tick.running);
}

void Recorder::onCommand(const protocol::Command& command, double wall_s) {
  if (command.kind == protocol::CommandKind::kStart) {
    startAt(command.sim_time);
    observeTime(command.sim_time, wall_s, true);
  }
  const CommandOutcome outcome = goals_.add(command);
  // A restarted recorder receives the command history again (transient local): into the goals,
  // not into the file a second time.
  if (recorded_commands_.count(command.seq) != 0) return;
  events_->append(detail::commandJson(command, toString(outcome)));
}

void Recorder::onEvent(const protocol::Event& event) {
  if (recorded_events_.count(event.seq) != 0) return;  // counted by an earlier life
  const bool counted = collisions_.add(event);
  events_->append(detail::eventJson(event, counted));
}

void Recorder::onGroundTruth(const protocol::GroundTruth& sample, double wall_s) {
  if (!started_ && sample.sim_time > 0.0) startAt(0.0);
  if (started_ && last_sample_ && sample.sim_time - last_sample_->sim_time > kGroundTruthGapS) {
    ground_truth_gap_s_ += sample.sim_time - last_sample_->sim_time;
  }
  observeTime(sample.sim_time, wall_s, true);
  last_sample_ = sample;
  if (!started_) return;
  if (goals_.advanceTo(sample.sim_time).formation) evaluator_.setDesired(goals_.desired());
  if (sample.sim_time + kTimeSlack < next_row_sim_) return;

  const SampleMetrics m = evaluator_.evaluate(sample);
  if (resumed_after_s_) recordResumedRow(m.sim_time);
  series_.add(m);
  last_row_ = m;
  writeRow(sample, m, wall_s);
  const double period = 1.0 / params_.rate_hz;
  next_row_sim_ = period * (std::floor(sample.sim_time / period + kTimeSlack) + 1.0);
}

void Recorder::onTrajectory(const protocol::AgentTrajectory& trajectory,
                            const protocol::ReceiveInfo& info) {
  TrajectoryReceipt receipt;
  // An age needs the current sim time: none while the clock is silent (a world restart) or not
  // heard yet by a restarted recorder.
  if (latest_wall_s_ - time_heard_wall_s_ < kClockFreshS) {
    receipt.age_s = sim_time_ - trajectory.stamp;
  }
  const int64_t sent_ns =
      trajectory.wall_stamp_ns != 0 ? trajectory.wall_stamp_ns : info.source_wall_ns;
  const auto id = static_cast<std::size_t>(trajectory.agent_id);
  if (id < params_.wall_clock_unknown.size() && params_.wall_clock_unknown[id]) {
    ++latency_unknown_;
  } else if (sent_ns != 0 && info.receive_wall_ns != 0) {
    receipt.latency_ms = static_cast<double>(info.receive_wall_ns - sent_ns) * 1e-6;
  }
  receipt.after_start = started_;
  if (!planning_.add(trajectory, receipt)) return;
  planning_rows_->append(detail::planningLine(sim_time_, trajectory, receipt));
}

Status Recorder::onMap(const protocol::ObstacleMap& map) {
  if (map_version_ != 0 && map.version == map_version_) return Status::success();
  const std::string_view bytes(reinterpret_cast<const char*>(map.octomap_binary.data()),
                               map.octomap_binary.size());
  auto tree = world::deserializeOctree(bytes, "map message v" + std::to_string(map.version));
  if (!tree) return tree.error();
  std::shared_ptr<const octomap::OcTree> shared = std::move(tree).value();
  evaluator_.setObstacles(std::make_shared<const world::CollisionWorld>(shared));
  map_version_ = map.version;
  if (recorded_maps_.count(map.version) == 0) events_->append(detail::mapJson(map));
  return Status::success();
}

}  // namespace flip::recorder
