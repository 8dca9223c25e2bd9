// Writes a resolved Scenario back as YAML, every field explicit, so that the copy a run keeps loads
// back to the same Scenario.
#include "sections.hpp"

namespace flip::scenario {
namespace {

using detail::formatNumber;

// Numbers go out as their shortest exact text; yaml-cpp writes such strings as plain scalars.
YAML::Emitter& number(YAML::Emitter& out, double value) { return out << formatNumber(value); }

void vec3(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < 3; ++i) number(out, v[i]);
  out << YAML::EndSeq;
}

void pair(YAML::Emitter& out, double a, double b) {
  out << YAML::Flow << YAML::BeginSeq;
  number(out, a);
  number(out, b);
  out << YAML::EndSeq;
}

void key(YAML::Emitter& out, const char* name) { out << YAML::Key << name << YAML::Value; }

void formation(YAML::Emitter& out, const FormationSpec& f) {
  out << YAML::BeginMap;
  key(out, "shape");
  out << toString(f.shape);
  key(out, "spacing_m");
  number(out, f.spacing_m);
  key(out, "seed");
  out << std::to_string(f.seed);
  if (f.shape == FormationShape::kExplicit) {
    key(out, "points");
    out << YAML::BeginSeq;
    for (const auto& p : f.points) vec3(out, p);
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

void world(YAML::Emitter& out, const WorldSpec& w) {
  const ForestSpec& f = w.map.forest;
  out << YAML::BeginMap;
  key(out, "map");
  out << YAML::BeginMap;
  key(out, "kind");
  out << toString(w.map.kind);
  key(out, "forest");
  out << YAML::BeginMap;
  key(out, "region_min");
  vec3(out, f.region_min);
  key(out, "region_max");
  vec3(out, f.region_max);
  key(out, "obstacle_count");
  out << std::to_string(f.obstacle_count);
  key(out, "radius_m");
  pair(out, f.radius_min_m, f.radius_max_m);
  key(out, "height_m");
  pair(out, f.height_min_m, f.height_max_m);
  key(out, "ring_count");
  out << std::to_string(f.ring_count);
  key(out, "seed");
  out << std::to_string(f.seed);
  key(out, "resolution_m");
  number(out, f.resolution_m);
  out << YAML::EndMap;
  if (!w.map.octomap_file.empty()) {
    key(out, "octomap_file");
    out << YAML::DoubleQuoted << w.map.octomap_file;
  }
  out << YAML::EndMap;
  key(out, "clock");
  out << YAML::BeginMap;
  key(out, "real_time_factor");
  number(out, w.clock.real_time_factor);
  key(out, "tick_hz");
  number(out, w.clock.tick_hz);
  key(out, "broadcast_hz");
  number(out, w.clock.broadcast_hz);
  key(out, "adaptive");
  out << (w.clock.adaptive ? "true" : "false");
  key(out, "lockstep");
  out << (w.clock.lockstep ? "true" : "false");
  out << YAML::EndMap;
  key(out, "tracking_noise_m");
  number(out, w.tracking_noise_m);
  out << YAML::EndMap;
}

void linkFields(YAML::Emitter& out, const LinkSpec& link) {
  key(out, "latency_ms");
  number(out, link.latency_ms);
  key(out, "jitter_ms");
  number(out, link.jitter_ms);
  key(out, "loss");
  number(out, link.loss);
  key(out, "gilbert_elliott");
  if (!link.gilbert_elliott) {
    out << "none";
  } else {
    out << YAML::Flow << YAML::BeginMap;
    key(out, "p_good_to_bad");
    number(out, link.gilbert_elliott->p_good_to_bad);
    key(out, "p_bad_to_good");
    number(out, link.gilbert_elliott->p_bad_to_good);
    key(out, "loss_in_bad");
    number(out, link.gilbert_elliott->loss_in_bad);
    out << YAML::EndMap;
  }
}

void network(YAML::Emitter& out, const NetworkSpec& n) {
  out << YAML::BeginMap;
  key(out, "seed");
  out << std::to_string(n.seed);
  key(out, "endpoint_discovery");
  out << toString(n.endpoint_discovery);
  key(out, "impair_from");
  out << toString(n.impair_from);
  if (!n.hosts.empty()) {
    key(out, "hosts");
    out << YAML::Flow << YAML::BeginSeq;
    for (const std::string& host : n.hosts) out << host;
    out << YAML::EndSeq;
  }
  key(out, "clocks_synchronized");
  out << (n.clocks_synchronized ? "true" : "false");
  key(out, "default");
  out << YAML::BeginMap;
  linkFields(out, n.default_link);
  out << YAML::EndMap;
  key(out, "partitions");
  out << YAML::BeginSeq;
  for (const auto& partition : n.partitions) {
    out << YAML::Flow << YAML::BeginMap;
    key(out, "groups");
    out << YAML::BeginSeq;
    for (const auto& group : partition.groups) {
      out << YAML::BeginSeq;
      for (const auto& e : group) out << YAML::DoubleQuoted << toString(e);
      out << YAML::EndSeq;
    }
    out << YAML::EndSeq;
    key(out, "from_s");
    number(out, partition.from_s);
    if (partition.until_s) {
      key(out, "until_s");
      number(out, *partition.until_s);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  key(out, "links");
  out << YAML::BeginSeq;
  for (const auto& link : n.links) {
    out << YAML::Flow << YAML::BeginMap;
    key(out, "from");
    out << YAML::DoubleQuoted << toString(link.from);
    key(out, "to");
    out << YAML::DoubleQuoted << toString(link.to);
    linkFields(out, link.link);
    if (link.from_s) {
      key(out, "from_s");
      number(out, *link.from_s);
    }
    if (link.until_s) {
      key(out, "until_s");
      number(out, *link.until_s);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

void faults(YAML::Emitter& out, const std::vector<FaultSpec>& list,
            const std::vector<ProcessFaultSpec>& process,
            const std::vector<ServiceFaultSpec>& services) {
  out << YAML::BeginSeq;
  for (const auto& f : services) {
    out << YAML::BeginMap;
    key(out, "process");
    out << toString(f.process);
    key(out, "type");
    out << "kill";
    key(out, "at_s");
    number(out, f.at_s);
    key(out, "until_s");
    number(out, f.until_s);
    out << YAML::EndMap;
  }
  for (const auto& f : process) {
    out << YAML::BeginMap;
    key(out, "agent");
    out << std::to_string(f.agent);
    key(out, "type");
    out << toString(f.kind);
    key(out, "at_s");
    number(out, f.at_s);
    if (f.until_s) {
      key(out, "until_s");
      number(out, *f.until_s);
    }
    if (f.body != KilledBody::kCoast) {
      key(out, "params");
      out << YAML::BeginMap;
      key(out, "body");
      out << toString(f.body);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  for (const auto& f : list) {
    out << YAML::BeginMap;
    key(out, "agent");
    out << std::to_string(f.agent);
    key(out, "type");
    out << protocol::toString(f.fault.kind);
    key(out, "at_s");
    number(out, f.at_s);
    if (f.until_s) {
      key(out, "until_s");
      number(out, *f.until_s);
    }
    const protocol::FaultKind kind = f.fault.kind;
    if (kind == protocol::FaultKind::kDrift || kind == protocol::FaultKind::kWander) {
      key(out, "params");
      out << YAML::BeginMap;
      if (kind == protocol::FaultKind::kDrift) {
        key(out, "velocity_mps");
        vec3(out, f.fault.drift_velocity_mps);
      } else {
        key(out, "radius_m");
        number(out, f.fault.wander_radius_m);
        key(out, "speed_mps");
        number(out, f.fault.wander_speed_mps);
      }
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void commands(YAML::Emitter& out, const std::vector<CommandSpec>& list) {
  out << YAML::BeginSeq;
  for (const auto& c : list) {
    out << YAML::BeginMap;
    key(out, "at_s");
    number(out, c.at_s);
    if (c.goal_center) {
      key(out, "goal_center");
      vec3(out, *c.goal_center);
    }
    if (c.formation) {
      key(out, "formation");
      formation(out, *c.formation);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace

std::string toYaml(const Scenario& s) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  key(out, "name");
  out << YAML::DoubleQuoted << s.name;
  key(out, "seed");
  out << std::to_string(s.seed);
  key(out, "duration_s");
  number(out, s.duration_s);
  key(out, "timeout_s");
  number(out, s.timeout_s);
  key(out, "security");
  out << (s.security ? "true" : "false");
  key(out, "agents");
  out << YAML::BeginMap;
  key(out, "count");
  out << std::to_string(s.agents.count);
  key(out, "radius_m");
  number(out, s.agents.radius_m);
  key(out, "start_center");
  vec3(out, s.agents.start_center);
  key(out, "goal_center");
  vec3(out, s.agents.goal_center);
  key(out, "formation");
  formation(out, s.agents.formation);
  out << YAML::EndMap;
  key(out, "world");
  world(out, s.world);
  key(out, "planner");
  out << YAML::BeginMap;
  key(out, "method");
  out << toString(s.planner.method);
  for (const auto& [name, value] : s.planner.overrides) {
    key(out, name.c_str());
    number(out, value);
  }
  out << YAML::EndMap;
  key(out, "network");
  network(out, s.network);
  key(out, "faults");
  faults(out, s.faults, s.process_faults, s.service_faults);
  key(out, "commands");
  commands(out, s.commands);
  key(out, "recorder");
  out << YAML::BeginMap;
  key(out, "rate_hz");
  number(out, s.recorder.rate_hz);
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace flip::scenario
