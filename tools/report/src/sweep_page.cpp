#include "flip/report/sweep_page.hpp"

#include "flip/report/csv_table.hpp"
#include "flip/report/json_numbers.hpp"
#include "flip/report/run_page.hpp"
#include "flip/report/text_file.hpp"
#include "flip/sweep/results.hpp"
#include "flip/sweep/sweep_dir.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace flip::report {

namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uintmax_t kMaxJsonBytes = std::uintmax_t{256} << 20;

Result<nlohmann::json> readJson(const fs::path& file) {
  auto text = readTextFile(file, kMaxJsonBytes);
  if (!text) return text.error();
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return Error{file.string() + ": not valid JSON"};
  return j;
}

struct PlannedRun {
  std::string id;
  int cell = 0;
  std::string label;
  std::string base;
  long long seed = 0;
  std::map<std::string, std::string> settings;  // key -> value, as in "key=value"
};

Result<std::vector<PlannedRun>> readPlan(const fs::path& file) {
  auto plan = readJson(file);
  if (!plan) return plan.error();
  if (!plan->is_array()) return Error{file.string() + ": not a list of runs"};
  std::vector<PlannedRun> runs;
  for (const nlohmann::json& j : *plan) {
    if (!j.is_object() || !j.contains("id") || !j["id"].is_string()) {
      return Error{file.string() + ": run " + std::to_string(runs.size()) + ": no id"};
    }
    PlannedRun r;
    r.id = j["id"].get<std::string>();
    r.cell = j.value("cell", 0);
    r.label = j.value("label", r.id);
    r.base = fs::path(j.value("base", std::string())).stem().string();
    r.seed = j.value("seed", 0LL);
    if (j.contains("set") && j["set"].is_array()) {
      for (const nlohmann::json& s : j["set"]) {
        if (!s.is_string()) continue;
        const std::string text = s.get<std::string>();
        const auto eq = text.find('=');
        if (eq == std::string::npos || text.substr(0, eq) == "seed") continue;
        r.settings[text.substr(0, eq)] = text.substr(eq + 1);
      }
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

struct Axis {
  std::string key;
  std::vector<std::string> values;  // first-seen order
  bool numeric = true;
};

std::string valueOf(const PlannedRun& r, const std::string& key) {
  if (key == "base") return r.base;
  const auto it = r.settings.find(key);
  return it == r.settings.end() ? std::string() : it->second;
}

std::vector<Axis> sweptAxes(const std::vector<PlannedRun>& runs) {
  std::vector<std::string> keys;
  std::set<std::string> seen;
  keys.push_back("base");
  for (const PlannedRun& r : runs) {
    for (const auto& [key, value] : r.settings) {
      if (seen.insert(key).second) keys.push_back(key);
    }
  }
  std::vector<Axis> axes;
  for (const std::string& key : keys) {
    Axis axis{key, {}, true};
    std::set<std::string> distinct;
    for (const PlannedRun& r : runs) {
      const std::string v = valueOf(r, key);
      if (distinct.insert(v).second) axis.values.push_back(v);
    }
    if (axis.values.size() < 2) continue;
    for (const std::string& v : axis.values) axis.numeric = axis.numeric && parseNumber(v);
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::string axisLabel(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

nlohmann::json axisValue(const Axis& axis, const std::string& value) {
  if (axis.numeric) return jsonNumber(*parseNumber(value));
  return value;
}

}  // namespace

bool isSweepDir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "plan.json", ec);
}

const std::vector<SweepMeasure>& sweepMeasures() {
  static const std::vector<SweepMeasure> kMeasures = {
      {"goal_fraction", "normal agents at the goal (fraction)", "at the goal (fraction)"},
      {"collisions", "collisions (obstacle + agent)", "collisions"},
      {"e_dist_normal_mean", "e_dist of the normal agents, time mean (m)", "e_dist normal (m)"},
      {"e_dist_mean", "e_dist of all agents, time mean (m)", "e_dist all (m)"},
      {"e_dist_normal_final", "e_dist of the normal agents at the end (m)", "e_dist final (m)"},
      {"laplacian_mean", "Laplacian distance, time mean", "Laplacian distance"},
      {"min_agent_distance_m", "minimum agent-agent distance (m)", "agent distance (m)"},
      {"min_obstacle_clearance_m", "minimum obstacle clearance (m)", "clearance (m)"},
      {"t_plan_mean_ms", "planning time, mean (ms)", "planning time (ms)"},
      {"plan_failures", "plan failures", "plan failures"},
      {"messages_dropped", "messages dropped", "messages dropped"},
      {"latency_p99_ms", "trajectory latency, 99th percentile (ms)", "latency p99 (ms)"},
      {"real_time_factor", "real-time factor kept", "real-time factor"},
      {"wall_s", "wall time of the run (s)", "wall time (s)"},
  };
  return kMeasures;
}

double measureValue(const std::string& key, const nlohmann::json& summary, double wall_s) {
  if (key == "wall_s") return wall_s;
  if (!summary.is_object()) return kNaN;
  const auto number = [&summary](const char* k) {
    return summary.contains(k) && summary[k].is_number() ? summary[k].get<double>() : kNaN;
  };
  if (key == "goal_fraction") {
    const double normal = number("normal_agents");
    return normal > 0.0 ? number("agents_reached_goal") / normal : kNaN;
  }
  if (key == "collisions") return number("collisions_obstacle") + number("collisions_agent");
  return number(key.c_str());
}

Result<SweepPage> buildSweepPage(const fs::path& sweep_dir, const SweepPageOptions& options) {
  auto plan = readPlan(sweep_dir / "plan.json");
  if (!plan) return plan.error();
  const std::map<std::string, sweep::RunRecord> records =
      sweep::readRecords(sweep_dir / "records.jsonl");
  SweepPage page;
  page.title = fs::absolute(sweep_dir).lexically_normal().filename().string();
  const std::vector<Axis> axes = sweptAxes(*plan);

  nlohmann::json runs = nlohmann::json::array();
  std::map<int, std::vector<std::size_t>> runs_of_cell;  // ok runs only
  std::map<int, std::pair<int, int>> counts;             // cell -> (ok, all)
  std::vector<std::map<std::string, double>> values(plan->size());
  for (std::size_t i = 0; i < plan->size(); ++i) {
    const PlannedRun& r = (*plan)[i];
    SweepRunEntry entry{r.id, sweep_dir / "runs" / r.id, false};
    entry.has_run_dir = isRunDir(entry.dir);
    const auto rec = records.find(r.id);
    std::string status = rec != records.end()    ? sweep::toString(rec->second.status)
                         : fs::exists(entry.dir) ? "interrupted"
                                                 : "not flown";
    nlohmann::json summary = nullptr;
    if (entry.has_run_dir) {
      if (auto s = readJson(entry.dir / "summary.json")) summary = std::move(*s);
    }
    nlohmann::json run_values = nlohmann::json::object();
    for (const SweepMeasure& m : sweepMeasures()) {
      const double v =
          measureValue(m.key, summary, rec != records.end() ? rec->second.wall_s : kNaN);
      values[i][m.key] = v;
      run_values[m.key] = jsonNumber(v);
    }
    auto& [ok, all] = counts[r.cell];
    ++all;
    if (status == "ok") {
      ++ok;
      runs_of_cell[r.cell].push_back(i);
    }
    const std::string href =
        entry.has_run_dir && options.run_href ? options.run_href(r.id) : std::string();
    runs.push_back({{"id", r.id},
                    {"cell", r.cell},
                    {"seed", r.seed},
                    {"status", status},
                    {"values", run_values},
                    {"href", href.empty() ? nlohmann::json() : nlohmann::json(href)}});
    page.runs.push_back(std::move(entry));
  }

  nlohmann::json cells = nlohmann::json::array();
  std::set<int> done;
  for (const PlannedRun& r : *plan) {
    if (!done.insert(r.cell).second) continue;
    nlohmann::json cell_axes = nlohmann::json::object();
    for (const Axis& a : axes) cell_axes[a.key] = axisValue(a, valueOf(r, a.key));
    nlohmann::json mean = nlohmann::json::object();
    nlohmann::json sd = nlohmann::json::object();
    for (const SweepMeasure& m : sweepMeasures()) {
      std::vector<double> v;
      for (std::size_t i : runs_of_cell[r.cell]) {
        if (std::isfinite(values[i][m.key])) v.push_back(values[i][m.key]);
      }
      const sweep::Spread s = sweep::spreadOf(v);
      mean[m.key] = jsonNumber(s.mean);
      sd[m.key] = jsonNumber(s.n > 0 ? s.sd : kNaN);
    }
    cells.push_back({{"cell", r.cell},
                     {"label", r.label},
                     {"axes", cell_axes},
                     {"runs", counts[r.cell].second},
                     {"ok", counts[r.cell].first},
                     {"mean", mean},
                     {"sd", sd}});
  }

  nlohmann::json axes_json = nlohmann::json::array();
  for (const Axis& a : axes) {
    nlohmann::json vals = nlohmann::json::array();
    for (const std::string& v : a.values) vals.push_back(axisValue(a, v));
    axes_json.push_back(
        {{"key", a.key}, {"label", axisLabel(a.key)}, {"values", vals}, {"numeric", a.numeric}});
  }
  nlohmann::json measures = nlohmann::json::array();
  for (const SweepMeasure& m : sweepMeasures()) {
    measures.push_back({{"key", m.key}, {"label", m.label}, {"short", m.short_label}});
  }
  if (!fs::exists(sweep_dir / "records.jsonl")) {
    page.warnings.push_back("records.jsonl: missing: no run has finished");
  }
  page.data = {{"kind", "sweep"},
               {"schema", 1},
               {"title", page.title},
               {"sweep_dir", fs::absolute(sweep_dir).lexically_normal().string()},
               {"generated_utc", options.generated_utc},
               {"up", options.up_href.empty() ? nlohmann::json() : nlohmann::json(options.up_href)},
               {"axes", axes_json},
               {"measures", measures},
               {"cells", cells},
               {"runs", runs},
               {"warnings", page.warnings}};
  return page;
}

}  // namespace flip::report
