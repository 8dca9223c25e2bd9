// Names of the scenario enums, endpoint matching and per-link lookup.
#include "flip/scenario/scenario.hpp"

#include "flip/planning/planner_params.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace flip::scenario {
namespace {

template <typename Enum, std::size_t N>
std::optional<Enum> lookup(const std::array<std::pair<Enum, const char*>, N>& table,
                           std::string_view name) {
  for (const auto& [value, text] : table) {
    if (name == text) return value;
  }
  return std::nullopt;
}

template <typename Enum, std::size_t N>
const char* nameOf(const std::array<std::pair<Enum, const char*>, N>& table, Enum value) {
  for (const auto& [candidate, text] : table) {
    if (candidate == value) return text;
  }
  return "unknown";
}

constexpr std::array<std::pair<FormationShape, const char*>, 7> kShapes{{
    {FormationShape::kCube, "cube"},
    {FormationShape::kHeart, "heart"},
    {FormationShape::kCone, "cone"},
    {FormationShape::kRandom, "random"},
    {FormationShape::kRectangle, "rectangle"},
    {FormationShape::kRocket, "rocket"},
    {FormationShape::kExplicit, "explicit"},
}};

constexpr std::array<std::pair<MapKind, const char*>, 3> kMapKinds{{
    {MapKind::kForest, "forest"},
    {MapKind::kOctomap, "octomap"},
    {MapKind::kEmpty, "empty"},
}};

constexpr std::array<std::pair<PlannerMethod, const char*>, 4> kMethods{{
    {PlannerMethod::kFlip, "flip"},
    {PlannerMethod::kLaplacian, "laplacian"},
    {PlannerMethod::kLaplacianSparse, "laplacian_sparse"},
    {PlannerMethod::kLaplacianClique, "laplacian_clique"},
}};

constexpr std::array<std::pair<EndpointDiscoveryMode, const char*>, 3> kDiscoveryModes{{
    {EndpointDiscoveryMode::kAuto, "auto"},
    {EndpointDiscoveryMode::kSimple, "simple"},
    {EndpointDiscoveryMode::kStatic, "static"},
}};

constexpr std::array<std::pair<ImpairFrom, const char*>, 2> kImpairFrom{{
    {ImpairFrom::kDiscovery, "discovery"},
    {ImpairFrom::kClockStart, "clock_start"},
}};

constexpr std::array<std::pair<ProcessFaultKind, const char*>, 2> kProcessFaults{{
    {ProcessFaultKind::kKill, "kill"},
    {ProcessFaultKind::kLateJoin, "late_join"},
}};

constexpr std::array<std::pair<KilledBody, const char*>, 3> kKilledBodies{{
    {KilledBody::kCoast, "coast"},
    {KilledBody::kHover, "hover"},
    {KilledBody::kFall, "fall"},
}};

constexpr std::array<std::pair<ServiceProcess, const char*>, 2> kServiceProcesses{{
    {ServiceProcess::kWorld, "world"},
    {ServiceProcess::kRecorder, "recorder"},
}};

}  // namespace

const char* toString(ProcessFaultKind kind) { return nameOf(kProcessFaults, kind); }
std::optional<ProcessFaultKind> processFaultKindFromString(std::string_view name) {
  return lookup(kProcessFaults, name);
}

const char* toString(KilledBody body) { return nameOf(kKilledBodies, body); }
std::optional<KilledBody> killedBodyFromString(std::string_view name) {
  return lookup(kKilledBodies, name);
}

const char* toString(ServiceProcess process) { return nameOf(kServiceProcesses, process); }
std::optional<ServiceProcess> serviceProcessFromString(std::string_view name) {
  return lookup(kServiceProcesses, name);
}

const char* toString(FormationShape shape) { return nameOf(kShapes, shape); }
std::optional<FormationShape> formationShapeFromString(std::string_view name) {
  return lookup(kShapes, name);
}

const char* toString(MapKind kind) { return nameOf(kMapKinds, kind); }
std::optional<MapKind> mapKindFromString(std::string_view name) { return lookup(kMapKinds, name); }

const char* toString(PlannerMethod method) { return nameOf(kMethods, method); }
std::optional<PlannerMethod> plannerMethodFromString(std::string_view name) {
  return lookup(kMethods, name);
}

const char* toString(EndpointDiscoveryMode mode) { return nameOf(kDiscoveryModes, mode); }
std::optional<EndpointDiscoveryMode> endpointDiscoveryModeFromString(std::string_view name) {
  return lookup(kDiscoveryModes, name);
}

const char* toString(ImpairFrom from) { return nameOf(kImpairFrom, from); }
std::optional<ImpairFrom> impairFromFromString(std::string_view name) {
  return lookup(kImpairFrom, name);
}

EndpointDiscoveryMode resolveEndpointDiscovery(EndpointDiscoveryMode mode, int agent_count,
                                               bool secured) {
  if (mode != EndpointDiscoveryMode::kAuto) {
    return mode;
  }
  return secured || agent_count >= kStaticDiscoveryFromAgents ? EndpointDiscoveryMode::kStatic
                                                              : EndpointDiscoveryMode::kSimple;
}

const std::vector<std::string>& plannerParameterNames() { return planning::plannerParamNames(); }

bool Endpoint::matches(const Endpoint& concrete) const {
  if (kind == Kind::kAny) return true;
  if (kind != concrete.kind) return false;
  return kind != Kind::kAgent || agent_id == concrete.agent_id;
}

std::string toString(const Endpoint& endpoint) {
  switch (endpoint.kind) {
    case Endpoint::Kind::kAgent:
      return std::to_string(endpoint.agent_id);
    case Endpoint::Kind::kWorld:
      return "world";
    case Endpoint::Kind::kRecorder:
      return "recorder";
    case Endpoint::Kind::kAny:
      break;
  }
  return "*";
}

bool PartitionSpec::cuts(const Endpoint& from, const Endpoint& to) const {
  const auto in = [](const std::vector<Endpoint>& group, const Endpoint& e) {
    return std::find(group.begin(), group.end(), e) != group.end();
  };
  return (in(groups[0], from) && in(groups[1], to)) || (in(groups[1], from) && in(groups[0], to));
}

LinkSpec linkFor(const NetworkSpec& network, const Endpoint& from, const Endpoint& to, double now) {
  for (const PartitionSpec& partition : network.partitions) {
    if (partition.activeAt(now) && partition.cuts(from, to)) {
      LinkSpec cut;
      cut.loss = 1.0;
      return cut;
    }
  }
  auto isWorld = [](const Endpoint& e) { return e.kind == Endpoint::Kind::kWorld; };
  for (const LinkOverride& link : network.links) {
    const bool wildcard_on_world = (isWorld(from) && link.from.kind == Endpoint::Kind::kAny) ||
                                   (isWorld(to) && link.to.kind == Endpoint::Kind::kAny);
    if (link.from.matches(from) && link.to.matches(to) && link.activeAt(now) &&
        !wildcard_on_world) {
      return link.link;
    }
  }
  return isWorld(from) || isWorld(to) ? LinkSpec{} : network.default_link;
}

int ClockSpec::ticksPerClockSample() const {
  if (lockstep || !(broadcast_hz < tick_hz)) return 1;
  return std::max(1, static_cast<int>(std::lround(tick_hz / broadcast_hz)));
}

}  // namespace flip::scenario
