// Readers for the network, faults and commands sections of a scenario file.
#include "sections.hpp"

#include "flip/common/ipv4.hpp"

#include <algorithm>
#include <charconv>

namespace flip::scenario::detail {
namespace {

// A sequence section: absent is empty, anything else but a sequence of at most `max_items` is a
// problem (a bound on what the world must issue and the transport carry).
bool isListOrAbsent(const YAML::Node& node, const std::string& path, const std::string& what,
                    Diagnostics& diag, std::size_t max_items) {
  if (!node.IsDefined()) return false;
  if (!node.IsSequence()) {
    diag.add(path, "expected a sequence of " + what + ", got " + describe(node));
    return false;
  }
  if (node.size() > max_items) {
    diag.add(path, "expected at most " + std::to_string(max_items) + " " + what + ", got " +
                       std::to_string(node.size()));
    return false;
  }
  return true;
}

// An absent map counts as empty, so its required keys are missing too.
void requireKey(MapReader& r, const std::string& key, const std::string& what) {
  if (!r.malformed() && !r.has(key)) r.diag().add(r.field(key), "required (" + what + ")");
}

void readLinkFields(MapReader& r, LinkSpec& link) {
  r.number("latency_ms", link.latency_ms, NumberRange::between(0.0, 60000.0));
  r.number("jitter_ms", link.jitter_ms, NumberRange::between(0.0, 60000.0));
  r.number("loss", link.loss, NumberRange::unit());
  const YAML::Node ge = r.take("gilbert_elliott");
  if (!ge.IsDefined()) return;
  if (ge.IsScalar() && ge.Scalar() == "none") {
    link.gilbert_elliott.reset();
    return;
  }
  GilbertElliottSpec model = link.gilbert_elliott.value_or(GilbertElliottSpec{});
  MapReader g(ge, r.field("gilbert_elliott"), r.diag());
  g.number("p_good_to_bad", model.p_good_to_bad, NumberRange::unit());
  g.number("p_bad_to_good", model.p_bad_to_good, NumberRange::unit());
  g.number("loss_in_bad", model.loss_in_bad, NumberRange::unit());
  g.finish();
  link.gilbert_elliott = model;
}

std::optional<Endpoint> readEndpoint(const YAML::Node& node, const std::string& field,
                                     Diagnostics& diag) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "*") return Endpoint{Endpoint::Kind::kAny, -1};
    if (text == "world") return Endpoint{Endpoint::Kind::kWorld, -1};
    if (text == "recorder") return Endpoint{Endpoint::Kind::kRecorder, -1};
    int id = -1;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
    if (ec == std::errc() && ptr == text.data() + text.size() && id >= 0) {
      return Endpoint{Endpoint::Kind::kAgent, id};
    }
  }
  diag.add(field, "expected an agent id >= 0, world, recorder or *, got " + describe(node));
  return std::nullopt;
}

// One partition group: agent ids, "a-b" id ranges, world, recorder.
std::vector<Endpoint> readGroup(const YAML::Node& node, const std::string& field,
                                Diagnostics& diag) {
  std::vector<Endpoint> group;
  if (!node.IsSequence() || node.size() == 0) {
    diag.add(field,
             "expected a non-empty list of agent ids, 'a-b' id ranges, world or recorder, "
             "got " +
                 describe(node));
    return group;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item = indexPath(field, i);
    const YAML::Node& n = node[i];
    if (n.IsScalar()) {
      const std::string& text = n.Scalar();
      const std::size_t dash = text.find('-');
      int lo = -1;
      int hi = -1;
      if (dash != std::string::npos && dash > 0) {
        const auto a = std::from_chars(text.data(), text.data() + dash, lo);
        const auto b = std::from_chars(text.data() + dash + 1, text.data() + text.size(), hi);
        if (a.ec == std::errc() && a.ptr == text.data() + dash && b.ec == std::errc() &&
            b.ptr == text.data() + text.size() && lo >= 0 && lo <= hi && hi < kMaxAgents) {
          for (int id = lo; id <= hi; ++id) group.push_back(Endpoint{Endpoint::Kind::kAgent, id});
          continue;
        }
      } else if (std::optional<Endpoint> e = readEndpoint(n, item, diag)) {
        if (e->kind == Endpoint::Kind::kAny) {
          diag.add(item, "'*' is not a group member; list the agents");
        } else {
          group.push_back(*e);
        }
        continue;
      } else {
        continue;  // readEndpoint reported it
      }
    }
    diag.add(item, "expected an agent id, an 'a-b' id range (a <= b < " +
                       std::to_string(kMaxAgents) + "), world or recorder, got " + describe(n));
  }
  return group;
}

// The fault kinds a file may name: every kind but none.
std::optional<protocol::FaultKind> fileFaultKind(std::string_view name) {
  const std::optional<protocol::FaultKind> kind = protocol::faultKindFromString(name);
  return kind == protocol::FaultKind::kNone ? std::nullopt : kind;
}

std::vector<std::string> fileFaultKindNames() {
  std::vector<std::string> names;
  for (uint8_t k = 1; k <= protocol::kMaxFaultKind; ++k) {
    names.emplace_back(protocol::toString(static_cast<protocol::FaultKind>(k)));
  }
  return names;
}

// network.hosts: distinct dotted IPv4 addresses, one per part of a run across hosts.
void readHosts(const YAML::Node& node, const std::string& path, Diagnostics& diag,
               std::vector<std::string>& hosts) {
  if (!isListOrAbsent(node, path, "IPv4 addresses, one per host", diag, kMaxHosts)) return;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string field = indexPath(path, i);
    if (!node[i].IsScalar() || !isIpv4(node[i].Scalar())) {
      diag.add(field, "expected a dotted IPv4 address such as 10.0.0.2, got " + describe(node[i]));
      continue;
    }
    if (std::find(hosts.begin(), hosts.end(), node[i].Scalar()) != hosts.end()) {
      diag.add(field, "'" + node[i].Scalar() + "' is listed twice (one entry per host)");
      continue;
    }
    hosts.push_back(node[i].Scalar());
  }
}

void readFaultParams(MapReader& r, FaultSpec& fault) {
  MapReader params(r.take("params"), r.field("params"), r.diag());
  switch (fault.fault.kind) {
    case protocol::FaultKind::kDrift:
      requireKey(params, "velocity_mps", "[vx, vy, vz] in m/s for a drift fault");
      params.vec3("velocity_mps", fault.fault.drift_velocity_mps);
      break;
    case protocol::FaultKind::kWander:
      params.number("radius_m", fault.fault.wander_radius_m, NumberRange::upTo(1000.0));
      params.number("speed_mps", fault.fault.wander_speed_mps, NumberRange::upTo(100.0));
      break;
    default:
      break;
  }
  params.finish();
}

}  // namespace

void readNetwork(MapReader& root, NetworkSpec& network) {
  MapReader r(root.take("network"), "network", root.diag());
  r.seed("seed", network.seed);
  r.choice("endpoint_discovery", network.endpoint_discovery, endpointDiscoveryModeFromString,
           enumNames(EndpointDiscoveryMode::kStatic));
  r.choice("impair_from", network.impair_from, impairFromFromString,
           enumNames(ImpairFrom::kClockStart));
  readHosts(r.take("hosts"), r.field("hosts"), r.diag(), network.hosts);
  r.boolean("clocks_synchronized", network.clocks_synchronized);
  MapReader def(r.take("default"), r.field("default"), r.diag());
  readLinkFields(def, network.default_link);
  def.finish();
  const YAML::Node partitions = r.take("partitions");
  if (isListOrAbsent(partitions, r.field("partitions"), "{groups, from_s, until_s} partitions",
                     r.diag(), kMaxPartitions)) {
    for (std::size_t i = 0; i < partitions.size(); ++i) {
      MapReader e(partitions[i], indexPath(r.field("partitions"), i), r.diag());
      PartitionSpec partition;
      requireKey(e, "groups", "two lists of agents (and world or recorder) to cut apart");
      if (e.has("groups")) {
        const YAML::Node groups = e.take("groups");
        if (!groups.IsSequence() || groups.size() != 2) {
          r.diag().add(e.field("groups"), "expected two groups, got " + describe(groups));
        } else {
          for (std::size_t k = 0; k < 2; ++k) {
            partition.groups[k] = readGroup(groups[k], indexPath(e.field("groups"), k), r.diag());
          }
        }
      }
      e.number("from_s", partition.from_s, NumberRange::nonNegative());
      if (e.has("until_s")) {
        double until_s = 0.0;
        e.number("until_s", until_s, NumberRange::nonNegative());
        partition.until_s = until_s;
      }
      e.finish();
      network.partitions.push_back(std::move(partition));
    }
  }
  const YAML::Node links = r.take("links");
  if (isListOrAbsent(links, r.field("links"), "{from, to, ...} links", r.diag(), kMaxLinks)) {
    for (std::size_t i = 0; i < links.size(); ++i) {
      MapReader e(links[i], indexPath(r.field("links"), i), r.diag());
      LinkOverride link{Endpoint{}, Endpoint{}, network.default_link};
      std::optional<Endpoint> from;
      std::optional<Endpoint> to;
      requireKey(e, "from", "agent id, world, recorder or *");
      requireKey(e, "to", "agent id, world, recorder or *");
      if (e.has("from")) from = readEndpoint(e.take("from"), e.field("from"), r.diag());
      if (e.has("to")) to = readEndpoint(e.take("to"), e.field("to"), r.diag());
      readLinkFields(e, link.link);
      if (e.has("from_s")) {
        double from_s = 0.0;
        e.number("from_s", from_s, NumberRange::nonNegative());
        link.from_s = from_s;
      }
      if (e.has("until_s")) {
        double until_s = 0.0;
        e.number("until_s", until_s, NumberRange::nonNegative());
        link.until_s = until_s;
      }
      e.finish();
      if (from && to) {
        link.from = *from;
        link.to = *to;
        network.links.push_back(link);
      }
    }
  }
  r.finish();
}

namespace {

// One `faults` entry; kill and late_join go to the process faults, the rest to the behaviour
// faults, so each list keeps the order of the file.
// A `process:` entry: the kill and restart of the world or the recorder.
void readServiceFault(MapReader& r, std::vector<ServiceFaultSpec>& service_faults) {
  requireKey(r, "type", "kill (the only fault of a service process)");
  requireKey(r, "at_s", "sim time of the kill, seconds");
  requireKey(r, "until_s", "sim time of the restart, seconds (the run needs the process back)");
  ServiceFaultSpec fault;
  r.choice("process", fault.process, serviceProcessFromString,
           enumNames(ServiceProcess::kRecorder));
  const YAML::Node type = r.take("type");
  if (type.IsDefined() && !(type.IsScalar() && type.Scalar() == "kill")) {
    r.diag().add(r.field("type"), "expected kill (a service process is only killed and restarted)");
  }
  r.number("at_s", fault.at_s, NumberRange::nonNegative());
  r.number("until_s", fault.until_s, NumberRange::nonNegative());
  r.finish();
  service_faults.push_back(fault);
}

void readFault(MapReader& r, std::vector<FaultSpec>& faults,
               std::vector<ProcessFaultSpec>& process_faults,
               std::vector<ServiceFaultSpec>& service_faults) {
  if (r.has("process") && !r.has("agent")) {
    readServiceFault(r, service_faults);
    return;
  }
  requireKey(r, "agent", "the abnormal agent's id; or process: world or recorder");
  requireKey(r, "type", "hover, drift, wander, ignore_formation, silent, crash, kill or late_join");
  requireKey(r, "at_s", "sim time the fault starts, seconds");
  int agent = 0;
  r.integer("agent", agent, NumberRange::integers(0, kMaxAgents - 1));
  const YAML::Node type = r.peek("type");
  if (type.IsScalar()) {
    if (const auto process = processFaultKindFromString(type.Scalar())) {
      r.take("type");
      ProcessFaultSpec fault;
      fault.agent = agent;
      fault.kind = *process;
      r.number("at_s", fault.at_s, NumberRange::nonNegative());
      if (r.has("until_s")) {
        if (*process == ProcessFaultKind::kLateJoin) {
          r.take("until_s");
          r.diag().add(r.field("until_s"), "a late_join has no end (it starts the agent at at_s)");
        } else {
          double until = 0.0;
          r.number("until_s", until, NumberRange::nonNegative());
          fault.until_s = until;
        }
      }
      if (*process == ProcessFaultKind::kKill) {
        MapReader params(r.take("params"), r.field("params"), r.diag());
        params.choice("body", fault.body, killedBodyFromString, enumNames(KilledBody::kFall));
        params.finish();
      }
      r.finish();
      process_faults.push_back(fault);
      return;
    }
  }
  FaultSpec fault;
  fault.agent = agent;
  std::vector<std::string> kinds = fileFaultKindNames();
  kinds.emplace_back(toString(ProcessFaultKind::kKill));
  kinds.emplace_back(toString(ProcessFaultKind::kLateJoin));
  const bool type_known = r.choice("type", fault.fault.kind, fileFaultKind, kinds);
  r.number("at_s", fault.at_s, NumberRange::nonNegative());
  if (r.has("until_s")) {
    double until = 0.0;
    r.number("until_s", until, NumberRange::nonNegative());
    fault.until_s = until;
  }
  if (type_known) {
    readFaultParams(r, fault);
  } else {
    r.take("params");
  }
  r.finish();
  faults.push_back(fault);
}

}  // namespace

void readFaults(MapReader& root, std::vector<FaultSpec>& faults,
                std::vector<ProcessFaultSpec>& process_faults,
                std::vector<ServiceFaultSpec>& service_faults) {
  const YAML::Node list = root.take("faults");
  if (!isListOrAbsent(list, "faults", "{agent, type, at_s} faults", root.diag(), kMaxFaults)) {
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader r(list[i], indexPath("faults", i), root.diag());
    readFault(r, faults, process_faults, service_faults);
  }
}

void readCommands(MapReader& root, const FormationSpec& base, std::vector<CommandSpec>& commands) {
  const YAML::Node list = root.take("commands");
  if (!isListOrAbsent(list, "commands", "{at_s, goal_center, formation} commands", root.diag(),
                      kMaxCommands)) {
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader r(list[i], indexPath("commands", i), root.diag());
    CommandSpec command;
    requireKey(r, "at_s", "sim time of the command, seconds");
    r.number("at_s", command.at_s, NumberRange::nonNegative());
    if (r.has("goal_center")) {
      Eigen::Vector3d goal = Eigen::Vector3d::Zero();
      r.vec3("goal_center", goal);
      command.goal_center = goal;
    }
    if (r.has("formation")) {
      command.formation = readFormation(r.take("formation"), r.field("formation"), r.diag(), base);
    }
    if (r.present() && !command.goal_center && !command.formation) {
      r.diag().add(r.field("goal_center"), "a command needs goal_center, formation or both");
    }
    r.finish();
    commands.push_back(command);
  }
}

}  // namespace flip::scenario::detail
