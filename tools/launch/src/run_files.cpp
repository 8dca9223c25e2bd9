// Run directory files: creation, atomic writes, JSON reading, status line and summary table.
#include "flip/launch/run_files.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace flip::launch {
namespace {

bool isEmptyDir(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) && std::filesystem::is_empty(dir, ec);
}

std::string number(const nlohmann::json& value, int decimals) {
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  if (!value.is_number()) return value.is_null() ? "-" : value.dump();
  const double v = value.get<double>();
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, v);
  return text;
}

std::string field(const std::optional<nlohmann::json>& json, const char* key, int decimals) {
  if (!json || !json->is_object() || !json->contains(key)) return "-";
  return number((*json)[key], decimals);
}

}  // namespace

Result<RunPaths> createRunDir(const std::optional<std::filesystem::path>& out,
                              const std::string& name, std::time_t now) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path dir;
  if (out) {
    dir = *out;
    if (fs::exists(dir, ec) && !isEmptyDir(dir)) {
      return Error{"flip_launch: --out " + dir.string() + ": exists and is not an empty directory"};
    }
    fs::create_directories(dir, ec);
  } else {
    std::tm local{};
    localtime_r(&now, &local);
    char stamp[32];
    std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &local);
    const fs::path base = fs::path("runs") / (name + "-" + stamp);
    fs::create_directories(base.parent_path(), ec);
    // mkdir is the claim: of two launchers started in the same second, one gets "-2".
    dir = base;
    for (int k = 2; !fs::create_directory(dir, ec) && !ec; ++k) {
      dir = base.string() + "-" + std::to_string(k);
    }
  }
  RunPaths paths{fs::absolute(dir).lexically_normal()};
  // logs/ is made with one mkdir too: a second launcher given the same --out at the same moment
  // fails here instead of sharing the directory.
  if (!ec && !fs::create_directory(paths.logs(), ec) && !ec) {
    return Error{"flip_launch: " + paths.dir.string() + ": another run took it"};
  }
  if (ec) return Error{"flip_launch: cannot create " + paths.logs().string() + ": " + ec.message()};
  return paths;
}

Status writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(getpid());
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    file << text;
    if (!file.flush()) return Error{"flip_launch: cannot write " + tmp.string()};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{"flip_launch: cannot write " + path.string() + ": " + ec.message()};
  return {};
}

std::optional<nlohmann::json> readJson(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) return std::nullopt;
  std::stringstream text;
  text << file.rdbuf();
  nlohmann::json json = nlohmann::json::parse(text.str(), nullptr, false);
  if (json.is_discarded()) return std::nullopt;
  return json;
}

nlohmann::json processesJson(const RunInfo& info, const std::vector<ProcessRecord>& records) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : records) {
    nlohmann::json p = {{"name", r.spec.name},        {"pid", r.pid},
                        {"state", toString(r.state)}, {"log", r.spec.log.string()},
                        {"exit_code", nullptr},       {"signal", nullptr},
                        {"ended_after_s", nullptr}};
    if (r.state != ProcessState::kRunning) {
      if (r.signal != 0) {
        p["signal"] = r.signal;
      } else {
        p["exit_code"] = r.exit_code;
      }
      p["ended_after_s"] = r.ended_after_s;
    }
    list.push_back(p);
  }
  return {{"scenario", info.scenario_name},
          {"domain_id", info.domain},
          {"pgid", info.pgid},
          {"launcher_pid", info.launcher_pid},
          {"outcome", info.outcome},
          {"interrupted_by", info.interrupted_by == 0 ? nlohmann::json(nullptr)
                                                      : nlohmann::json(info.interrupted_by)},
          {"processes", list}};
}

std::string statusLine(bool ready, const std::optional<nlohmann::json>& progress, double wall_s,
                       double duration_s, int failures) {
  char wall[32];
  std::snprintf(wall, sizeof(wall), "wall %.0f s", wall_s);
  const std::string crashed = failures > 0 ? "  FAILED " + std::to_string(failures) : "";
  if (!ready) return "discovering  " + std::string(wall) + crashed;
  char duration[32];
  std::snprintf(duration, sizeof(duration), "%.0f", duration_s);
  return "flying  sim " + field(progress, "sim_time_s", 1) + "/" + duration + " s  rtf " +
         field(progress, "real_time_factor", 2) + "  e_dist " + field(progress, "e_dist", 3) +
         "  collisions " + field(progress, "collisions", 0) + "  " + wall + crashed;
}

std::string describeEnd(const ProcessRecord& r) {
  switch (r.state) {
    case ProcessState::kRunning:
      return r.spec.name + " is running";
    case ProcessState::kExited:
      return r.spec.name + " exited";
    case ProcessState::kStopped:
      return r.spec.name + " stopped";
    case ProcessState::kKilled:
      return r.spec.name + " did not stop within the grace period and was killed";
    case ProcessState::kKilledAsScheduled:
      return r.spec.name + " was killed as the scenario scheduled";
    case ProcessState::kCrashed:
      break;
  }
  if (r.signal != 0) {
    const char* abbrev = sigabbrev_np(r.signal);
    return r.spec.name + " crashed: killed by signal " + std::to_string(r.signal) + " (SIG" +
           (abbrev != nullptr ? abbrev : "?") + ")";
  }
  return r.spec.name + " crashed: exit code " + std::to_string(r.exit_code);
}

std::string overloadWarning(const nlohmann::json& summary, double replan_lead_s) {
  if (!summary.is_object() || !(replan_lead_s > 0.0)) return {};
  const auto plan_ms = summary.find("t_plan_mean_ms");
  const auto rtf = summary.find("real_time_factor");
  if (plan_ms == summary.end() || rtf == summary.end() || !plan_ms->is_number() ||
      !rtf->is_number()) {
    return {};
  }
  const double late_s = plan_ms->get<double>() * 1e-3 * rtf->get<double>();
  if (!(late_s > replan_lead_s)) return {};
  char line[400];
  std::snprintf(line, sizeof(line),
                "warning: a plan took %.0f ms of wall time on average, %.2f s of sim time at "
                "real-time factor %.3g, more than the %.2f s lead a plan has: the agents could "
                "not keep up with the clock (world.clock.adaptive, a lower "
                "world.clock.real_time_factor or --agent-nice 0 gives them the time)\n",
                plan_ms->get<double>(), late_s, rtf->get<double>(), replan_lead_s);
  return line;
}

std::string summaryTable(const nlohmann::json& summary) {
  static const std::vector<std::string> kOrder = {
      "agents",           "agents_reached_goal", "collisions_obstacle", "collisions_agent",
      "e_dist_mean",      "e_dist_normal_mean",  "e_dist_final",        "t_plan_mean_ms",
      "t_plan_std_ms",    "sim_duration_s",      "wall_duration_s",     "real_time_factor",
      "messages_dropped", "processes_crashed"};
  if (!summary.is_object()) return "summary.json is not a JSON object\n";
  std::vector<std::pair<std::string, std::string>> rows;
  for (const auto& key : kOrder) {
    if (summary.contains(key)) rows.emplace_back(key, number(summary[key], 3));
  }
  for (const auto& [key, value] : summary.items()) {
    if (std::find(kOrder.begin(), kOrder.end(), key) == kOrder.end()) {
      rows.emplace_back(key, value.is_number() ? number(value, 3) : value.dump());
    }
  }
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size());
  std::string table;
  for (const auto& [key, value] : rows) {
    table += "  " + key + std::string(width - key.size() + 2, ' ') + value + "\n";
  }
  return table;
}

}  // namespace flip::launch
