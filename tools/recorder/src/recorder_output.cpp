// The recorder's output side: opening the files, metric and network rows, periodic flushes,
// progress.json, summary.json and agents.csv.
#include "flip/recorder/recorder.hpp"

#include "record_lines.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace flip::recorder {
namespace {

// Keeps the first error of a sequence of file operations.
void keepFirst(Status& first, const Status& next) {
  if (first.ok() && !next.ok()) first = next;
}

}  // namespace

Status Recorder::openFiles() {
  const std::filesystem::path& dir = params_.run_dir;
  auto open = [&](const char* name, const char* header, std::unique_ptr<RowWriter>& out) {
    auto w = params_.resume ? RowWriter::openForAppend(dir / name, header)
                            : RowWriter::open(dir / name, header);
    if (!w) return Status(w.error());
    out = std::move(w).value();
    return Status::success();
  };
  Status s = open("metrics.csv", detail::kMetricsHeader, metrics_);
  if (s) s = open("positions.csv", detail::kPositionsHeader, positions_);
  if (s) s = open("planning.csv", detail::kPlanningHeader, planning_rows_);
  if (s) s = open("network.csv", detail::kNetworkHeader, network_rows_);
  if (s) s = open("events.jsonl", "", events_);
  return s;
}

void Recorder::writeRow(const protocol::GroundTruth& sample, const SampleMetrics& m,
                        double wall_s) {
  const double since_start = anchor_ ? wall_s - anchor_->first : 0.0;
  metrics_->append(detail::metricsLine(m, since_start, collisions_, goals_.goalCenter()));
  if (!params_.write_positions) return;
  for (const protocol::AgentState& a : sample.agents) {
    positions_->append(detail::positionLine(sample.sim_time, a));
  }
}

void Recorder::writeNetworkRows() {
  const double t = std::isnan(sim_time_) ? 0.0 : sim_time_;
  for (int i = 0; i < planning_.agents(); ++i) {
    const AgentPlanning& a = planning_.agent(i);
    uint64_t& written = network_written_[static_cast<size_t>(i)];
    if (!a.has_network || a.trajectories == written) continue;
    written = a.trajectories;
    network_rows_->append(detail::networkLine(t, static_cast<uint32_t>(i), a.network));
  }
  if (own_network_) {
    const uint64_t mark = own_network_->datagrams_received + own_network_->samples_accepted +
                          own_network_->samples_rejected;
    if (mark != own_network_written_) {
      own_network_written_ = mark;
      const auto self = static_cast<uint32_t>(planning_.agents() + 1);  // RunLayout recorder
      // Over all the recorder's lives, so that the last row is the total.
      network_rows_->append(
          detail::networkLine(t, self, combined(own_network_before_, *own_network_)));
    }
  }
}

Status Recorder::flushAll() {
  Status first;
  for (RowWriter* w : {metrics_.get(), positions_.get(), planning_rows_.get(), network_rows_.get(),
                       events_.get()}) {
    keepFirst(first, w->flush());
  }
  return first;
}

Status Recorder::tick(double wall_s) {
  latest_wall_s_ = std::max(latest_wall_s_, wall_s);
  Status first;
  // One period for every file: they flush together, so a crash loses at most one period.
  if (last_flush_s_ < 0.0 || wall_s - last_flush_s_ >= params_.flush_period_s) {
    last_flush_s_ = wall_s;
    writeNetworkRows();
    keepFirst(first, flushAll());
  }
  // A resumed recorder reports progress once it hears the clock: until then its sim time is its
  // predecessor's last row, and the launcher times the scheduled faults by it.
  const bool time_known = !params_.resume || time_heard_wall_s_ > -1e300;
  if (time_known &&
      (last_progress_s_ < 0.0 || wall_s - last_progress_s_ >= params_.progress_period_s)) {
    last_progress_s_ = wall_s;
    keepFirst(first,
              writeFileAtomically(params_.run_dir / "progress.json", toJson(progress(wall_s))));
  }
  if (params_.summary_period_s > 0.0 && started_ &&
      (last_summary_s_ < 0.0 || wall_s - last_summary_s_ >= params_.summary_period_s)) {
    last_summary_s_ = wall_s;
    keepFirst(first, writeFileAtomically(params_.run_dir / "summary.json", toJson(summary())));
  }
  return first;
}

Status Recorder::finish(double wall_s) {
  if (last_sample_) {
    if (started_) goals_.advanceTo(last_sample_->sim_time);
    evaluator_.setDesired(goals_.desired());
    final_row_ = evaluator_.evaluate(*last_sample_);
  }
  writeNetworkRows();
  Status first = flushAll();
  keepFirst(first,
            writeFileAtomically(params_.run_dir / "progress.json", toJson(progress(wall_s))));
  keepFirst(first, writeAgentsFile());
  RunSummary s = summary();
  s.final = true;
  keepFirst(first, writeFileAtomically(params_.run_dir / "summary.json", toJson(s)));
  return first;
}

RunSummary Recorder::summary() const {
  RunSummary s;
  s.agents = goals_.agents();
  s.collisions_obstacle = collisions_.obstacleCollisions();
  s.collisions_agent = collisions_.agentCollisions();
  s.rows = series_.rows();
  s.e_dist_mean = series_.eDist().mean();
  s.e_dist_normal_mean = series_.eDistNormal().mean();
  s.laplacian_mean = series_.laplacian().mean();
  s.min_agent_distance_m = series_.agentDistance().min();
  s.min_obstacle_clearance_m = series_.clearance().min();
  const SampleMetrics& last = final_row_ ? *final_row_ : last_row_;
  s.e_dist_final = last.e_dist.value;
  s.e_dist_normal_final = last.e_dist_normal.value;
  if (last_sample_) {
    const GoalReach reach = goalReach(*last_sample_, goals_, params_.goal_tolerance_m);
    s.normal_agents = reach.normal_agents;
    s.agents_reached_goal = reach.reached;
  }
  s.t_plan_mean_ms = planning_.planTime().mean();
  s.t_plan_std_ms = planning_.planTime().stddev();
  s.plans = planning_.plans();
  s.plan_failures = planning_.planFailures();
  s.message_age_mean_s = planning_.age().mean();
  s.latency_p50_ms = planning_.latencyQuantile(0.5);
  s.latency_p99_ms = planning_.latencyQuantile(0.99);
  s.latency_unknown_samples = latency_unknown_;
  const protocol::NetworkStats own =
      combined(own_network_before_, own_network_.value_or(protocol::NetworkStats{}));
  const bool has_own = own_network_ || restarts_ > 0;
  const NetworkTotals net = planning_.network(has_own ? &own : nullptr);
  s.messages_dropped = net.messagesDropped();
  s.messages_delayed = net.datagrams_delayed;
  s.samples_rejected = net.samples_rejected;
  s.network_processes = net.processes;
  s.recorder_restarts = restarts_;
  s.recorder_gap_s = gap_s_;
  s.ground_truth_gap_s = ground_truth_gap_s_;
  if (started_ && anchor_) {
    s.sim_duration_s = latest_.second - start_sim_;
    s.wall_duration_s = latest_.first - anchor_->first;
    const double sim_span = latest_.second - anchor_->second;
    if (s.wall_duration_s > 0.0) s.real_time_factor = sim_span / s.wall_duration_s;
  }
  return s;
}

Progress Recorder::progress(double wall_s) const {
  Progress p;
  p.started = started_;
  p.sim_time_s = std::isnan(sim_time_) ? 0.0 : sim_time_;
  if (window_.size() >= 2) {
    const double wall = window_.back().first - window_.front().first;
    if (wall > 0.0) p.real_time_factor = (window_.back().second - window_.front().second) / wall;
  }
  p.e_dist = last_row_.e_dist.value;
  p.e_dist_normal = last_row_.e_dist_normal.value;
  p.collisions = collisions_.total();
  p.agents = last_row_.agents;
  p.normal_agents = last_row_.normal_agents;
  p.wall_s = anchor_ ? wall_s - anchor_->first : 0.0;
  return p;
}

Status Recorder::writeAgentsFile() const {
  std::string text = std::string(detail::kAgentsHeader) + "\n";
  std::optional<GoalReach> reach;
  std::vector<const protocol::AgentState*> state(static_cast<size_t>(goals_.agents()), nullptr);
  if (last_sample_) {
    reach = goalReach(*last_sample_, goals_, params_.goal_tolerance_m);
    for (const protocol::AgentState& a : last_sample_->agents) {
      if (a.id < state.size()) state[a.id] = &a;
    }
  }
  for (int i = 0; i < goals_.agents(); ++i) {
    const AgentPlanning& a = planning_.agent(i);
    const protocol::AgentState* st = state[static_cast<size_t>(i)];
    const double distance = reach ? reach->distance_m[static_cast<size_t>(i)] : kNoValue;
    const bool normal =
        st != nullptr && (st->flags & (protocol::kAgentAbnormal | protocol::kAgentDown)) == 0;
    CsvLine line;
    line.add(i).add(a.trajectories).add(a.plans).add(a.plan_failures);
    line.add(a.plan_ms.mean()).add(a.plan_ms.stddev()).add(a.ofps_ms.mean());
    line.add(a.age_s.mean()).add(a.latency_ms.mean()).add(static_cast<int>(a.last_status));
    for (int k = 0; k < 3; ++k) line.add(st != nullptr ? st->position[k] : kNoValue);
    line.add(st != nullptr ? static_cast<int>(st->flags) : -1).add(distance);
    line.add(normal && distance <= params_.goal_tolerance_m ? 1 : 0);
    line.add(a.network.datagrams_received).add(a.network.datagrams_dropped);
    line.add(a.network.datagrams_delayed).add(a.network.samples_rejected);
    text += line.str() + "\n";
  }
  return writeFileAtomically(params_.run_dir / "agents.csv", text);
}

}  // namespace flip::recorder
