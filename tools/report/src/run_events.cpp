#include "flip/report/run_events.hpp"

#include <nlohmann/json.hpp>

#include <set>

namespace flip::report {

namespace {

std::optional<int> agentField(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number_integer()) return std::nullopt;
  return j[key].get<int>();
}

std::optional<Eigen::Vector3d> positionField(const nlohmann::json& j) {
  if (!j.contains("position") || !j["position"].is_array() || j["position"].size() != 3) {
    return std::nullopt;
  }
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    if (!j["position"][i].is_number()) return std::nullopt;
    p[i] = j["position"][i].get<double>();
  }
  return p;
}

std::string agentText(const std::vector<int>& agents) {
  if (agents.size() == 2) {
    return "agents " + std::to_string(agents[0]) + " and " + std::to_string(agents[1]);
  }
  return agents.empty() ? std::string("the swarm") : "agent " + std::to_string(agents[0]);
}

std::optional<RunEvent> worldEvent(const nlohmann::json& j, std::set<int>& down) {
  const std::string kind = j.value("kind", "");
  RunEvent e;
  e.t = j.value("sim_time", 0.0);
  e.kind = kind;
  e.position = positionField(j);
  if (const auto a = agentField(j, "agent")) e.agents.push_back(*a);
  if (const auto o = agentField(j, "other")) e.agents.push_back(*o);
  const std::string who = agentText(e.agents);
  if (kind == "collision_agent" || kind == "collision_obstacle") {
    if (!j.value("counted_start", false)) return std::nullopt;
    e.event_class = "collision";
    e.label = kind == "collision_agent" ? who + " collide" : who + " hits an obstacle";
  } else if (kind == "fault_start" || kind == "fault_end") {
    e.event_class = "fault";
    const std::string fault = j.value("detail", std::string());
    e.label = who + (kind == "fault_start" ? " turns abnormal" : " is normal again") +
              (fault.empty() ? "" : " (" + fault + ")");
  } else if (kind == "agent_down") {
    e.event_class = "down";
    if (!e.agents.empty()) down.insert(e.agents[0]);
    e.label = who + " goes down";
  } else if (kind == "agent_up") {
    if (e.agents.empty() || down.erase(e.agents[0]) == 0) return std::nullopt;
    e.event_class = "down";
    e.label = who + " is back";
  } else {
    return std::nullopt;
  }
  return e;
}

std::optional<RunEvent> commandEvent(const nlohmann::json& j) {
  const std::string kind = j.value("kind", "");
  if (kind != "goal_change" && kind != "formation_change") return std::nullopt;
  RunEvent e;
  e.t = j.value("sim_time", 0.0);
  e.kind = kind;
  e.event_class = "command";
  e.label = kind == "goal_change" ? "new goal" : "new formation";
  return e;
}

}  // namespace

RunEvents parseEventLines(const std::vector<std::string>& lines) {
  RunEvents out;
  std::set<int> down;
  for (const std::string& line : lines) {
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object()) {
      ++out.bad_lines;
      continue;
    }
    const std::string type = j.value("type", "");
    std::optional<RunEvent> e;
    try {
      if (type == "event") e = worldEvent(j, down);
      if (type == "command") e = commandEvent(j);
    } catch (const nlohmann::json::exception&) {  // a field of the wrong type
      ++out.bad_lines;
      continue;
    }
    if (e) out.events.push_back(std::move(*e));
  }
  return out;
}

}  // namespace flip::report
