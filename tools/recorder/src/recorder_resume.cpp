// A restarted recorder (flip_recorder --resume) takes up the record its predecessor left in the
// run directory: the files are the state, read back row by row through the same statistics.
#include "flip/recorder/recorder.hpp"

#include "record_lines.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

namespace flip::recorder {
namespace {

// Column counts of the files' rows (the headers of record_lines.cpp).
constexpr std::size_t kMetricsColumns = 21;
constexpr std::size_t kPlanningColumns = 16;
constexpr std::size_t kNetworkColumns = 8;

// One CSV row of numbers; text fields (the status) come back NaN. False when the column count
// differs (a row of another format).
bool numbers(const std::string& line, std::size_t columns, std::vector<double>& out) {
  out.clear();
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = line.find(',', begin);
    const std::string field = line.substr(begin, end == std::string::npos ? end : end - begin);
    char* parsed_end = nullptr;
    const double v = std::strtod(field.c_str(), &parsed_end);
    const bool whole = !field.empty() && parsed_end == field.c_str() + field.size();
    out.push_back(whole ? v : std::nan(""));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return out.size() == columns;
}

// Calls row(fields) for every data row of a CSV file (the header skipped); returns the count of
// rows read and of rows refused for their column count.
template <typename Row>
std::pair<std::size_t, std::size_t> forEachRow(const std::filesystem::path& path,
                                               std::size_t columns, Row row) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header (openForAppend checked it)
  std::vector<double> fields;
  std::size_t read = 0, refused = 0;
  while (std::getline(in, line)) {
    if (numbers(line, columns, fields)) {
      row(fields);
      ++read;
    } else {
      ++refused;
    }
  }
  return {read, refused};
}

double jsonNumber(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

planning::FormationError formationError(double value) {
  planning::FormationError e;
  e.value = value;
  e.status = std::isfinite(value) ? planning::FormationErrorStatus::kOk
                                  : planning::FormationErrorStatus::kTooFewAgents;
  return e;
}

}  // namespace

void Recorder::recordStart() {
  if (start_recorded_) return;
  start_recorded_ = true;
  events_->append(detail::startJson(start_sim_, anchor_->first, anchor_->second));
}

void Recorder::recordResumedRow(double sim_time) {
  gap_s_ += sim_time - *resumed_after_s_;
  events_->append(detail::resumedJson(*resumed_after_s_, sim_time));
  resumed_after_s_.reset();
}

void Recorder::replayEventLine(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (!j.is_object()) return;
  const std::string type = j.value("type", "");
  const auto seq = j.find("seq");
  const bool has_seq = seq != j.end() && seq->is_number_unsigned();
  if (type == "event" && has_seq) {
    recorded_events_.insert(seq->get<uint32_t>());
    const auto kind = detail::eventKindFromName(j.value("kind", ""));
    if (!kind) return;
    protocol::Event e;
    e.kind = *kind;
    e.sim_time = jsonNumber(j, "sim_time");
    e.end_time = jsonNumber(j, "end_time");
    e.agent_id = j.value("agent", 0u);
    const auto other = j.find("other");
    e.other_id = other != j.end() && other->is_number_unsigned() ? other->get<uint32_t>()
                                                                 : protocol::kNoAgent;
    collisions_.add(e);
  } else if (type == "command" && has_seq) {
    recorded_commands_.insert(seq->get<uint32_t>());
  } else if (type == "map" && j.contains("version") && j["version"].is_number_unsigned()) {
    recorded_maps_.insert(j["version"].get<uint32_t>());
  } else if (type == "recorder" && j.value("record", "") == "start") {
    start_recorded_ = true;
    started_ = true;
    start_sim_ = jsonNumber(j, "sim_time");
    anchor_ = std::make_pair(jsonNumber(j, "anchor_wall_s"), jsonNumber(j, "anchor_sim_time"));
    latest_ = *anchor_;
  } else if (type == "recorder" && j.value("record", "") == "restarted") {
    ++restarts_;
  } else if (type == "recorder" && j.value("record", "") == "resumed") {
    gap_s_ += jsonNumber(j, "first_row_after_s") - jsonNumber(j, "last_row_before_s");
  }
}

void Recorder::replayMetricsRow(const std::vector<double>& f) {
  SampleMetrics m;
  m.sim_time = f[0];
  m.agents = static_cast<int>(f[3]);
  m.normal_agents = static_cast<int>(f[4]);
  m.abnormal_agents = static_cast<int>(f[5]);
  m.down_agents = static_cast<int>(f[6]);
  m.colliding_agents = static_cast<int>(f[7]);
  m.e_dist = formationError(f[8]);
  m.e_dist_normal = formationError(f[9]);
  m.laplacian = f[10];
  m.min_agent_distance_m = f[11];
  m.closest_first = static_cast<int>(f[12]);
  m.closest_second = static_cast<int>(f[13]);
  m.min_obstacle_clearance_m = f[14];
  m.min_clearance_agent = static_cast<int>(f[15]);
  series_.add(m);
  last_row_ = m;
  sim_time_ = m.sim_time;
  if (anchor_) latest_ = {anchor_->first + f[1], m.sim_time};
  const double period = 1.0 / params_.rate_hz;
  next_row_sim_ = period * (std::floor(m.sim_time / period + 1e-9) + 1.0);
}

void Recorder::replayPlanningRow(const std::vector<double>& f) {
  protocol::AgentTrajectory t;
  t.agent_id = static_cast<uint32_t>(f[1]);
  t.seq = static_cast<uint32_t>(f[2]);
  t.planner.status = static_cast<uint8_t>(f[7]);
  t.planner.plan_time_ms = f[9];
  t.planner.ofps_time_ms = f[10];
  TrajectoryReceipt receipt;
  receipt.age_s = f[13];
  receipt.latency_ms = f[14];
  receipt.after_start = f[15] == 1.0;
  planning_.add(t, receipt);
  if (std::isfinite(f[0])) sim_time_ = std::isnan(sim_time_) ? f[0] : std::max(sim_time_, f[0]);
}

Status Recorder::resumeFromFiles() {
  const std::filesystem::path& dir = params_.run_dir;
  {
    std::ifstream events(dir / "events.jsonl");
    std::string line;
    while (std::getline(events, line)) replayEventLine(line);
  }
  const auto metrics = forEachRow(dir / "metrics.csv", kMetricsColumns,
                                  [this](const std::vector<double>& f) { replayMetricsRow(f); });
  const auto planning = forEachRow(dir / "planning.csv", kPlanningColumns,
                                   [this](const std::vector<double>& f) { replayPlanningRow(f); });
  std::map<uint32_t, protocol::NetworkStats> latest;
  const auto network =
      forEachRow(dir / "network.csv", kNetworkColumns, [&latest](const std::vector<double>& f) {
        protocol::NetworkStats s;
        s.datagrams_received = static_cast<uint64_t>(f[2]);
        s.datagrams_dropped = static_cast<uint64_t>(f[3]);
        s.datagrams_delayed = static_cast<uint64_t>(f[4]);
        s.delay_mean_ms = f[5];
        s.samples_accepted = static_cast<uint64_t>(f[6]);
        s.samples_rejected = static_cast<uint64_t>(f[7]);
        latest[static_cast<uint32_t>(f[1])] = s;
      });
  const auto self = static_cast<uint32_t>(planning_.agents() + 1);  // RunLayout recorder
  for (const auto& [participant, stats] : latest) {
    if (participant == self) {
      own_network_before_ = stats;
    } else {
      planning_.restoreNetwork(static_cast<int>(participant), stats);
    }
  }
  for (int i = 0; i < planning_.agents(); ++i) {
    network_written_[static_cast<size_t>(i)] = planning_.agent(i).trajectories;
  }
  events_->append(detail::restartedJson(++restarts_));
  if (metrics.first > 0) resumed_after_s_ = sim_time_;
  resume_note_ = "resumed: " + std::to_string(metrics.first) + " rows, " +
                 std::to_string(planning.first) + " trajectories, " +
                 std::to_string(recorded_events_.size()) + " events, " +
                 std::to_string(network.first) + " network rows taken up; restart " +
                 std::to_string(restarts_);
  const std::size_t refused = metrics.second + planning.second + network.second;
  if (refused > 0) resume_note_ += "; " + std::to_string(refused) + " malformed rows left out";
  return Status::success();
}

}  // namespace flip::recorder
