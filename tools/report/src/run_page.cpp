#include "flip/report/run_page.hpp"

#include "flip/planning/planner.hpp"
#include "flip/protocol/agent_status.hpp"
#include "flip/report/base64.hpp"
#include "flip/report/csv_table.hpp"
#include "flip/report/json_numbers.hpp"
#include "flip/report/run_events.hpp"
#include "flip/report/series.hpp"
#include "flip/report/text_file.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/sim_world/world_map.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace flip::report {

namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// summary.json, events.jsonl and the scenario are small; a larger file is not the recorder's.
constexpr std::uintmax_t kMaxSmallFileBytes = std::uintmax_t{64} << 20;

std::vector<std::string> lineList(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

struct Context {
  const fs::path& dir;
  const RunPageOptions& options;
  RunPage& page;
  std::set<std::string> missing;  // the run's files that are not there (one warning names them)
  void warn(const std::string& file, const std::string& what) {
    page.warnings.push_back(file + ": " + what);
  }
  bool has(const std::string& file) const { return missing.count(file) == 0; }
};

const char* const kRunFiles[] = {"summary.json", "scenario.yaml", "metrics.csv",  "positions.csv",
                                 "planning.csv", "network.csv",   "events.jsonl", "agents.csv"};

// One of the run's CSV files, or nothing: missing (the one warning names it) or unreadable
// (warned).
std::optional<CsvTable> readTable(Context& c, const std::string& file) {
  if (!c.has(file)) return std::nullopt;
  auto table = readCsvFile(c.dir / file);
  if (!table) {
    c.warn(file, table.error().message);
    return std::nullopt;
  }
  return std::move(*table);
}

nlohmann::json seriesJson(const Series& series) {
  nlohmann::json out = {{"t", numberArray(series.t)}};
  for (const SeriesColumn& column : series.columns) out[column.name] = numberArray(column.values);
  return out;
}

nlohmann::json metricsSeries(Context& c) {
  const auto table = readTable(c, "metrics.csv");
  if (!table) return nullptr;
  const struct {
    const char* name;
    Reduce reduce;
  } kColumns[] = {{"e_dist", Reduce::kMean},
                  {"e_dist_normal", Reduce::kMean},
                  {"laplacian", Reduce::kMean},
                  {"min_agent_distance_m", Reduce::kMin},
                  {"min_obstacle_clearance_m", Reduce::kMin},
                  {"colliding_agents", Reduce::kMax},
                  {"down_agents", Reduce::kMax},
                  {"abnormal_agents", Reduce::kMax}};
  const std::vector<double> t = table->numbers("sim_time_s");
  Series series;
  std::vector<std::vector<double>> columns;
  for (const auto& column : kColumns) columns.push_back(table->numbers(column.name));
  for (std::size_t c_i = 0; c_i < std::size(kColumns); ++c_i) {
    series.columns.push_back({kColumns[c_i].name, {}, kColumns[c_i].reduce});
  }
  for (std::size_t row = 0; row < t.size(); ++row) {
    if (!std::isfinite(t[row])) continue;  // before the start
    series.t.push_back(t[row]);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      series.columns[k].values.push_back(row < columns[k].size() ? columns[k][row] : kNaN);
    }
  }
  return seriesJson(downsample(series, c.options.max_series_points));
}

nlohmann::json planningSeries(Context& c) {
  if (!c.has("planning.csv")) return nullptr;
  std::vector<PlanSample> samples;
  std::optional<std::size_t> t_col, status_col, ms_col, after_col;
  const Status read = forEachCsvRow(
      c.dir / "planning.csv",
      [&](const std::vector<std::string>& h) {
        const CsvTable header(h, {});
        t_col = header.find("sim_time_s");
        status_col = header.find("status");
        ms_col = header.find("plan_ms");
        after_col = header.find("after_start");
      },
      [&](const std::vector<std::string>& row) {
        if (!t_col || !status_col || !ms_col || !after_col) return;
        const std::size_t need = std::max({*t_col, *status_col, *ms_col, *after_col});
        if (row.size() <= need || parseNumber(row[*after_col]).value_or(0.0) != 1.0) return;
        const double status = parseNumber(row[*status_col]).value_or(255.0);
        // Replans only, as the summary counts them (docs/metrics.md, "Planning").
        if (status < 0.0 || !protocol::isPlanStatusCode(static_cast<std::uint8_t>(status)) ||
            static_cast<planning::PlanStatus>(static_cast<int>(status)) ==
                planning::PlanStatus::kHolding) {
          return;
        }
        samples.push_back(
            {parseNumber(row[*t_col]).value_or(kNaN), parseNumber(row[*ms_col]).value_or(kNaN)});
      });
  if (!read) {
    c.warn("planning.csv", read.error().message);
    return nullptr;
  }
  const PlanningBuckets b = planningBuckets(samples, c.options.planning_bucket_s);
  return {{"bucket_s", b.bucket_s},
          {"t", numberArray(b.t)},
          {"mean_ms", numberArray(b.mean_ms)},
          {"max_ms", numberArray(b.max_ms)},
          {"replans", numberArray(b.replans)}};
}

nlohmann::json networkSeries(Context& c) {
  const auto table = readTable(c, "network.csv");
  if (!table) return nullptr;
  const auto t = table->numbers("sim_time_s");
  const auto participant = table->numbers("participant");
  const auto dropped = table->numbers("datagrams_dropped");
  const auto delayed = table->numbers("datagrams_delayed");
  const auto rejected = table->numbers("samples_rejected");
  std::vector<NetworkSample> samples;
  for (std::size_t i = 0; i < t.size() && i < participant.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(participant[i])) continue;
    const auto value = [i](const std::vector<double>& v) {
      return i < v.size() && std::isfinite(v[i]) ? v[i] : 0.0;
    };
    samples.push_back(
        {t[i], static_cast<int>(participant[i]), value(dropped), value(delayed), value(rejected)});
  }
  const NetworkTotals totals = networkTotals(samples);
  Series series{totals.t,
                {{"dropped", totals.dropped, Reduce::kLast},
                 {"delayed", totals.delayed, Reduce::kLast},
                 {"rejected", totals.rejected, Reduce::kLast}}};
  return seriesJson(downsample(series, c.options.max_series_points));
}

nlohmann::json eventList(const RunEvents& events) {
  nlohmann::json out = nlohmann::json::array();
  for (const RunEvent& e : events.events) {
    out.push_back({{"t", e.t},
                   {"kind", e.kind},
                   {"class", e.event_class},
                   {"agents", e.agents},
                   {"label", e.label}});
  }
  return out;
}

nlohmann::json collisionList(const RunEvents& events) {
  nlohmann::json out = nlohmann::json::array();
  for (const RunEvent& e : events.events) {
    if (e.event_class != "collision") continue;
    nlohmann::json position = nullptr;
    if (e.position) position = {e.position->x(), e.position->y(), e.position->z()};
    out.push_back({{"t", e.t}, {"agents", e.agents}, {"position", position}});
  }
  return out;
}

nlohmann::json agentTable(Context& c) {
  const auto table = readTable(c, "agents.csv");
  if (!table) return nullptr;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : table->rows()) {
    nlohmann::json cells = nlohmann::json::array();
    for (const std::string& field : row) {
      const auto v = parseNumber(field);
      if (v) {
        cells.push_back(jsonNumber(*v));
      } else {
        cells.push_back(field);
      }
    }
    rows.push_back(std::move(cells));
  }
  return {{"columns", table->header()}, {"rows", rows}};
}

// positions.csv grouped by row time; n agents (columns), wider ids are left out.
std::vector<PositionFrame> readFrames(Context& c, int n) {
  std::vector<PositionFrame> frames;
  std::optional<std::size_t> cols[6];  // t, agent, x, y, z, flags
  const Status read = forEachCsvRow(
      c.dir / "positions.csv",
      [&](const std::vector<std::string>& h) {
        const CsvTable header(h, {});
        const char* names[] = {"sim_time_s", "agent", "x", "y", "z", "flags"};
        for (int k = 0; k < 6; ++k) cols[k] = header.find(names[k]);
      },
      [&](const std::vector<std::string>& row) {
        double v[6];
        for (int k = 0; k < 6; ++k) {
          if (!cols[k] || *cols[k] >= row.size()) return;
          v[k] = parseNumber(row[*cols[k]]).value_or(kNaN);
        }
        if (!std::isfinite(v[0]) || !(v[1] >= 0.0) || v[1] >= n) return;
        if (frames.empty() || frames.back().t != v[0]) {
          PositionFrame f;
          f.t = v[0];
          f.positions = Eigen::Matrix3Xd::Constant(3, n, kNaN);
          f.flags.assign(static_cast<std::size_t>(n), 0);
          frames.push_back(std::move(f));
        }
        const auto i = static_cast<Eigen::Index>(v[1]);
        frames.back().positions.col(i) << v[2], v[3], v[4];
        frames.back().flags[static_cast<std::size_t>(i)] =
            std::isfinite(v[5]) ? static_cast<std::uint8_t>(v[5]) : 0;
      });
  if (!read) c.warn("positions.csv", read.error().message + ": no replay");
  return frames;
}

DesiredTimeline desiredTimeline(const scenario::Scenario& s) {
  DesiredTimeline timeline;
  const auto placements = sim_world::placements(s);
  if (!placements || placements->size() < 2) return timeline;
  timeline.from_t.push_back(-std::numeric_limits<double>::infinity());
  timeline.formations.push_back((*placements)[1].formation);
  for (std::size_t i = 0; i < s.commands.size() && i + 2 < placements->size(); ++i) {
    timeline.from_t.push_back(s.commands[i].at_s);
    timeline.formations.push_back((*placements)[i + 2].formation);
  }
  return timeline;
}

nlohmann::json boundsJson(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
}

nlohmann::json replayData(Context& c, const scenario::Scenario* s, int agents,
                          const RunEvents& events, std::string& map_summary) {
  if (!c.has("positions.csv")) return nullptr;
  const std::vector<PositionFrame> frames = readFrames(c, agents);
  if (frames.empty()) {
    c.warn("positions.csv", "no position rows: no replay");
    return nullptr;
  }
  const DesiredTimeline desired = s != nullptr ? desiredTimeline(*s) : DesiredTimeline{};
  const ReplayFrames replay = buildReplayFrames(frames, desired, c.options.max_agent_frames);
  nlohmann::json obstacles = obstaclesJson({}, nullptr);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const PositionFrame& f : frames) {
    for (Eigen::Index i = 0; i < f.positions.cols(); ++i) {
      if (!f.positions.col(i).allFinite()) continue;
      lo = lo.cwiseMin(f.positions.col(i));
      hi = hi.cwiseMax(f.positions.col(i));
    }
  }
  lo.z() = std::min(lo.z(), 0.0);
  if (s != nullptr) {
    sim_world::MapParams params;
    params.serialize = false;
    const auto map = sim_world::buildWorldMap(*s, params);
    if (map) {
      map_summary = map->summary;
      std::optional<VoxelCloud> voxels;
      if (s->world.map.kind == scenario::MapKind::kOctomap) {
        voxels = occupiedVoxels(*map->tree, c.options.max_voxels);
      }
      obstacles = obstaclesJson(map->obstacles, voxels ? &*voxels : nullptr);
      lo = lo.cwiseMin(map->message.bounds_min);
      hi = hi.cwiseMax(map->message.bounds_max);
    } else {
      c.warn("scenario.yaml", "the map could not be rebuilt: " + map.error().message);
    }
  }
  return {{"frames", replay.t.size()},
          {"agents", replay.agents},
          {"stride", replay.stride},
          {"t", numberArray(replay.t)},
          {"radius_m", s != nullptr ? s->agents.radius_m : 0.15},
          {"trail_s", 3.0},
          {"positions", encodeFloat32(replay.positions)},
          {"flags", encodeUint8(replay.flags)},
          {"ghost", encodeFloat32(replay.ghost)},
          {"bounds", boundsJson(lo, hi)},
          {"obstacles", obstacles},
          {"collisions", collisionList(events)}};
}

std::string networkText(const scenario::NetworkSpec& n) {
  const scenario::LinkSpec& l = n.default_link;
  std::ostringstream out;
  out << "loss " << l.loss << (l.gilbert_elliott ? " (bursty)" : "") << ", latency " << l.latency_ms
      << " ms";
  if (l.jitter_ms > 0.0) out << " +- " << l.jitter_ms << " ms";
  if (!n.links.empty()) out << ", " << n.links.size() << " link overrides";
  if (!n.partitions.empty()) out << ", " << n.partitions.size() << " partitions";
  return out.str();
}

nlohmann::json infoJson(const scenario::Scenario* s, int agents, const std::string& map_summary) {
  if (s == nullptr) return {{"agents", agents}};
  std::vector<int> abnormal;
  for (const scenario::FaultSpec& f : s->faults) abnormal.push_back(f.agent);
  return {{"agents", s->agents.count},
          {"radius_m", s->agents.radius_m},
          {"collision_distance_m", 2.0 * s->agents.radius_m},
          {"method", scenario::toString(s->planner.method)},
          {"duration_s", s->duration_s},
          {"seed", s->seed},
          {"formation", scenario::toString(s->agents.formation.shape)},
          {"map",
           map_summary.empty() ? std::string(scenario::toString(s->world.map.kind)) : map_summary},
          {"network", networkText(s->network)},
          {"real_time_factor", s->world.clock.real_time_factor},
          {"abnormal_agents", abnormal}};
}

}  // namespace

bool isRunDir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "summary.json", ec) ||
         fs::is_regular_file(dir / "metrics.csv", ec);
}

nlohmann::json headline(const nlohmann::json& summary) {
  nlohmann::json out = nlohmann::json::object();
  if (!summary.is_object()) return out;
  for (const char* key : {"agents", "agents_reached_goal", "normal_agents", "collisions_obstacle",
                          "collisions_agent", "e_dist_normal_mean", "e_dist_mean", "t_plan_mean_ms",
                          "messages_dropped", "real_time_factor", "sim_duration_s"}) {
    if (summary.contains(key)) out[key] = summary[key];
  }
  return out;
}

Result<RunPage> buildRunPage(const fs::path& run_dir, const RunPageOptions& options) {
  if (!isRunDir(run_dir)) {
    return Error{run_dir.string() + ": not a run directory (no summary.json or metrics.csv)"};
  }
  RunPage page;
  Context c{run_dir, options, page, {}};
  page.id = fs::absolute(run_dir).lexically_normal().filename().string();
  if (page.id.empty()) page.id = fs::absolute(run_dir).lexically_normal().parent_path().filename();

  std::string missing_list;
  for (const char* file : kRunFiles) {
    std::error_code ec;
    if (fs::exists(run_dir / file, ec)) continue;
    c.missing.insert(file);
    missing_list += std::string(missing_list.empty() ? "" : ", ") + file;
  }
  if (!missing_list.empty()) {
    c.warn("missing", missing_list + " (the run did not finish, or is not a whole run directory)");
  }

  nlohmann::json summary = nullptr;
  if (c.has("summary.json")) {
    const auto text = readTextFile(run_dir / "summary.json", kMaxSmallFileBytes);
    summary = text ? nlohmann::json::parse(*text, nullptr, false) : nlohmann::json();
    if (!summary.is_object()) {
      c.warn("summary.json", text ? "not a JSON object" : text.error().message);
      summary = nullptr;
    }
  }

  std::optional<scenario::Scenario> s;
  if (c.has("scenario.yaml")) {
    if (auto loaded = scenario::loadScenario(run_dir / "scenario.yaml")) {
      s = std::move(*loaded);
    } else {
      c.warn("scenario.yaml", loaded.error().message);
    }
  }
  int agents = s ? s->agents.count : 0;
  if (agents == 0 && summary.is_object() && summary.contains("agents") &&
      summary["agents"].is_number_integer()) {
    agents = summary["agents"].get<int>();
  }

  RunEvents events;
  if (c.has("events.jsonl")) {
    const auto text = readTextFile(run_dir / "events.jsonl", kMaxSmallFileBytes);
    if (text) events = parseEventLines(lineList(*text));
    if (!text) c.warn("events.jsonl", text.error().message);
  }

  std::string map_summary;
  nlohmann::json replay = nullptr;
  if (options.replay && agents > 0) {
    replay = replayData(c, s ? &*s : nullptr, agents, events, map_summary);
  }
  page.title = s ? s->name : page.id;
  page.data = {{"kind", "run"},
               {"schema", 1},
               {"title", page.title},
               {"id", page.id},
               {"run_dir", fs::absolute(run_dir).lexically_normal().string()},
               {"generated_utc", options.generated_utc},
               {"up", options.up_href.empty() ? nlohmann::json() : nlohmann::json(options.up_href)},
               {"summary", summary},
               {"info", infoJson(s ? &*s : nullptr, agents, map_summary)},
               {"series", metricsSeries(c)},
               {"planning", planningSeries(c)},
               {"network", networkSeries(c)},
               {"events", eventList(events)},
               {"agents", agentTable(c)},
               {"replay", replay}};
  if (events.bad_lines > 0) {
    c.warn("events.jsonl", std::to_string(events.bad_lines) + " lines that are not events");
  }
  page.data["warnings"] = page.warnings;
  return page;
}

}  // namespace flip::report
