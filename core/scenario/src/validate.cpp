// Checks across fields of a scenario: agent ids against the count, formation shapes against the
// count (through flip::planning::makeFormation), times against the duration, goal against start.
#include "sections.hpp"

#include "flip/planning/formations.hpp"
#include "flip/protocol/host_layout.hpp"
#include "flip/scenario/formation.hpp"

#include <algorithm>
#include <limits>

namespace flip::scenario::detail {
namespace {

std::string num(double value) { return formatNumber(value); }

void checkFormation(const FormationSpec& formation, const AgentsSpec& agents,
                    const std::string& path, Diagnostics& diag) {
  const double min_gap = 2.0 * agents.radius_m;
  const bool is_explicit = formation.shape == FormationShape::kExplicit;
  if (!is_explicit && formation.spacing_m <= min_gap) {
    diag.add(path + ".spacing_m", "expected a number > 2 * agents.radius_m (" + num(min_gap) +
                                      "), got " + num(formation.spacing_m));
    return;
  }
  const auto points = static_cast<int>(formation.points.size());
  if (is_explicit && points != agents.count) {
    diag.add(path + ".points", "expected " + std::to_string(agents.count) +
                                   " points (agents.count), got " + std::to_string(points));
    return;
  }
  if (!planning::shapeFromName(toString(formation.shape))) {
    diag.add(path + ".shape", "not supported by the planner");
    return;
  }
  const auto made = desiredFormation(formation, agents.count);
  if (!made) {
    diag.add(path, made.error().message);
    return;
  }
  if (!is_explicit) return;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < formation.points.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      closest = std::min(closest, (formation.points[i] - formation.points[j]).norm());
    }
  }
  if (closest < min_gap) {
    diag.add(path + ".points", "two points are " + num(closest) +
                                   " m apart, closer than 2 * agents.radius_m (" + num(min_gap) +
                                   ")");
  }
}

void checkForest(const ForestSpec& forest, Diagnostics& diag) {
  const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    if (forest.region_min[i] >= forest.region_max[i]) {
      diag.add("world.map.forest.region_max", std::string("expected more than region_min on ") +
                                                  axes[i] + " (" + num(forest.region_min[i]) +
                                                  "), got " + num(forest.region_max[i]));
    }
  }
  const double room = forest.region_max.z() - forest.region_min.z();
  if (room > 0.0 && forest.height_max_m > room) {
    diag.add("world.map.forest.height_m", "the tallest cylinder (" + num(forest.height_max_m) +
                                              " m) exceeds the region height (" + num(room) +
                                              " m)");
  }
}

void checkAgentId(int id, const AgentsSpec& agents, const std::string& field, Diagnostics& diag) {
  if (id >= agents.count) {
    diag.add(field, "agent " + std::to_string(id) + " does not exist (agents.count is " +
                        std::to_string(agents.count) + ")");
  }
}

void checkTime(double at_s, double duration_s, const std::string& field, Diagnostics& diag) {
  if (at_s >= duration_s) {
    diag.add(field, "expected a time before the end of the run (duration_s " + num(duration_s) +
                        "), got " + num(at_s));
  }
}

void checkFaults(const Scenario& s, Diagnostics& diag) {
  constexpr double kForever = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    const FaultSpec& f = s.faults[i];
    const std::string path = indexPath("faults", i);
    checkAgentId(f.agent, s.agents, path + ".agent", diag);
    checkTime(f.at_s, s.duration_s, path + ".at_s", diag);
    if (f.until_s && *f.until_s <= f.at_s) {
      diag.add(path + ".until_s",
               "expected a time after at_s (" + num(f.at_s) + "), got " + num(*f.until_s));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const FaultSpec& g = s.faults[j];
      if (g.agent != f.agent) continue;
      if (f.at_s < g.until_s.value_or(kForever) && g.at_s < f.until_s.value_or(kForever)) {
        diag.add(path, "overlaps " + indexPath("faults", j) + " for agent " +
                           std::to_string(f.agent) + "; an agent has one fault at a time");
      }
    }
  }
}

// Kill and late_join entries: paths name them by their place among the process faults of the
// file ("process fault 1 (kill of agent 3)"), since the two kinds of fault share `faults`.
void checkProcessFaults(const Scenario& s, Diagnostics& diag) {
  int late = 0;
  for (std::size_t i = 0; i < s.process_faults.size(); ++i) {
    const ProcessFaultSpec& f = s.process_faults[i];
    const std::string path = "faults (" + std::string(toString(f.kind)) + " of agent " +
                             std::to_string(f.agent) + " at " + num(f.at_s) + " s)";
    checkAgentId(f.agent, s.agents, path + ".agent", diag);
    checkTime(f.at_s, s.duration_s, path + ".at_s", diag);
    if (f.kind == ProcessFaultKind::kLateJoin) {
      ++late;
      if (f.at_s <= 0.0) diag.add(path + ".at_s", "a late join needs at_s > 0");
    }
    if (f.until_s && f.body == KilledBody::kFall) {
      diag.add(path + ".until_s", "a body that fell does not fly again: restart a coast or hover");
    }
    if (f.until_s) {
      if (*f.until_s <= f.at_s) {
        diag.add(path + ".until_s",
                 "expected a time after at_s (" + num(f.at_s) + "), got " + num(*f.until_s));
      } else {
        checkTime(*f.until_s, s.duration_s, path + ".until_s", diag);
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const ProcessFaultSpec& g = s.process_faults[j];
      if (g.agent != f.agent) continue;
      if (f.absentFrom() < g.absentUntil() && g.absentFrom() < f.absentUntil()) {
        diag.add(path, std::string("overlaps the ") + toString(g.kind) + " at " + num(g.at_s) +
                           " s of the same agent; an agent's process is absent once at a time");
      }
    }
  }
  if (s.agents.count > 0 && late >= s.agents.count) {
    diag.add("faults", "every agent joins late; at least one must fly from the start");
  }
}

// Kills of the world and the recorder: each in the flight and back before its end, one at a time;
// the world's only with a free-running clock (in lockstep the agents wait for its ticks).
void checkServiceFaults(const Scenario& s, Diagnostics& diag) {
  for (std::size_t i = 0; i < s.service_faults.size(); ++i) {
    const ServiceFaultSpec& f = s.service_faults[i];
    const std::string path =
        "faults (kill of the " + std::string(toString(f.process)) + " at " + num(f.at_s) + " s)";
    checkTime(f.at_s, s.duration_s, path + ".at_s", diag);
    if (f.process == ServiceProcess::kWorld && s.world.clock.lockstep) {
      diag.add(path + ".process",
               "the world cannot be restarted in lockstep (world.clock.lockstep): the agents wait "
               "for its ticks");
    }
    if (f.until_s <= f.at_s) {
      diag.add(path + ".until_s",
               "expected a time after at_s (" + num(f.at_s) + "), got " + num(f.until_s));
    } else {
      checkTime(f.until_s, s.duration_s, path + ".until_s", diag);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const ServiceFaultSpec& g = s.service_faults[j];
      if (g.process == f.process && f.at_s < g.until_s && g.at_s < f.until_s) {
        diag.add(path, "overlaps the kill at " + num(g.at_s) + " s of the same process");
      }
    }
  }
}

}  // namespace

// A run across hosts: every host flies agents; what only one host's launcher can do stays there.
void checkHosts(const Scenario& s, Diagnostics& diag) {
  const auto& hosts = s.network.hosts;
  if (hosts.empty()) return;
  if (static_cast<int>(hosts.size()) > s.agents.count) {
    diag.add("network.hosts", std::to_string(hosts.size()) + " hosts for " +
                                  std::to_string(s.agents.count) +
                                  " agents (agents.count): every host flies at least one agent");
    return;
  }
  if (s.security) {
    diag.add("network.hosts",
             "a secured run (security: true) cannot span hosts yet: each host's launcher would "
             "make its own certificate authority");
  }
  // Process faults are timed by the launcher on the recorder's progress.json, which only the
  // first host has.
  const protocol::HostLayout layout(protocol::RunLayout{static_cast<uint32_t>(s.agents.count)},
                                    hosts);
  for (std::size_t i = 0; i < s.process_faults.size(); ++i) {
    const ProcessFaultSpec& f = s.process_faults[i];
    const int agent = f.agent;
    if (agent >= 0 && agent < s.agents.count && layout.partOf(static_cast<uint32_t>(agent)) != 0) {
      diag.add("faults (" + std::string(toString(f.kind)) + " of agent " + std::to_string(agent) +
                   " at " + num(f.at_s) + " s).agent",
               "agent " + std::to_string(agent) + " flies on host " +
                   std::to_string(layout.partOf(static_cast<uint32_t>(agent)) + 1) + " of " +
                   std::to_string(hosts.size()) +
                   ": process faults need the agent on the first host (agents 0.." +
                   std::to_string(layout.agentsOf(0) - 1) + "), whose launcher sees the clock");
    }
  }
}

void validateAcrossFields(const Scenario& s, Diagnostics& diag) {
  const AgentsSpec& agents = s.agents;
  const double gap = (agents.goal_center - agents.start_center).norm();
  if (gap < 2.0 * agents.radius_m) {
    diag.add("agents.goal_center", "is " + num(gap) +
                                       " m from agents.start_center; the goal must differ from "
                                       "the start by more than 2 * agents.radius_m");
  }
  checkFormation(agents.formation, agents, "agents.formation", diag);
  if (s.world.map.kind == MapKind::kForest) checkForest(s.world.map.forest, diag);
  checkFaults(s, diag);
  checkProcessFaults(s, diag);
  checkServiceFaults(s, diag);
  checkHosts(s, diag);
  for (std::size_t i = 0; i < s.network.partitions.size(); ++i) {
    const PartitionSpec& partition = s.network.partitions[i];
    const std::string path = indexPath("network.partitions", i);
    for (size_t k = 0; k < 2; ++k) {
      for (const Endpoint& e : partition.groups[k]) {
        if (e.kind == Endpoint::Kind::kAgent) {
          checkAgentId(e.agent_id, agents, indexPath(path + ".groups", k), diag);
        }
      }
    }
    for (const Endpoint& e : partition.groups[0]) {
      if (std::find(partition.groups[1].begin(), partition.groups[1].end(), e) !=
          partition.groups[1].end()) {
        diag.add(path + ".groups", toString(e) + " is in both groups");
        break;
      }
    }
    if (partition.until_s && *partition.until_s <= partition.from_s) {
      diag.add(path + ".until_s", "expected a time after from_s (" + num(partition.from_s) +
                                      "), got " + num(*partition.until_s));
    }
  }
  for (std::size_t i = 0; i < s.network.links.size(); ++i) {
    const LinkOverride& link = s.network.links[i];
    const std::string path = indexPath("network.links", i);
    if (link.from.kind == Endpoint::Kind::kAgent) {
      checkAgentId(link.from.agent_id, agents, path + ".from", diag);
    }
    if (link.to.kind == Endpoint::Kind::kAgent) {
      checkAgentId(link.to.agent_id, agents, path + ".to", diag);
    }
    if (link.from_s && link.until_s && *link.until_s <= *link.from_s) {
      diag.add(path + ".until_s", "expected a time after from_s (" + num(*link.from_s) + "), got " +
                                      num(*link.until_s));
    }
  }
  for (std::size_t i = 0; i < s.commands.size(); ++i) {
    const CommandSpec& c = s.commands[i];
    const std::string path = indexPath("commands", i);
    checkTime(c.at_s, s.duration_s, path + ".at_s", diag);
    if (c.formation) checkFormation(*c.formation, agents, path + ".formation", diag);
  }
}

}  // namespace flip::scenario::detail
