// Readers for the agents, world, planner and recorder sections of a scenario file.
#include "sections.hpp"

#include "flip/planning/planner.hpp"
#include "flip/planning/planner_params.hpp"

#include <cmath>

namespace flip::scenario::detail {
namespace {

// The planner's messages read "planner.<name>: <reason>", one per line: the same field and reason
// as ours, so they are reported as they are.
void reportPlannerErrors(const std::string& text, Diagnostics& diag) {
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    const std::size_t colon = line.find(": ");
    if (colon != std::string::npos) {
      diag.add(line.substr(0, colon), line.substr(colon + 2));
    } else if (!line.empty()) {
      diag.add("planner", line);
    }
    begin = end + 1;
  }
}

}  // namespace

FormationSpec readFormation(const YAML::Node& node, const std::string& path, Diagnostics& diag,
                            const FormationSpec& base) {
  FormationSpec formation = base;
  MapReader r(node, path, diag);
  r.choice("shape", formation.shape, formationShapeFromString,
           enumNames(FormationShape::kExplicit));
  r.number("spacing_m", formation.spacing_m, NumberRange::upTo(100.0));
  r.seed("seed", formation.seed);
  const YAML::Node points = r.take("points");
  const bool is_explicit = formation.shape == FormationShape::kExplicit;
  if (points.IsDefined()) {
    if (!is_explicit) {
      diag.add(r.field("points"), "only used with shape: explicit (shape is " +
                                      std::string(toString(formation.shape)) + ")");
    } else if (!points.IsSequence() || points.size() == 0) {
      diag.add(r.field("points"),
               "expected a sequence of [x, y, z] offsets, got " + describe(points));
    } else if (points.size() > static_cast<std::size_t>(kMaxAgents)) {
      diag.add(r.field("points"), "expected at most " + std::to_string(kMaxAgents) +
                                      " points (one per agent), got " +
                                      std::to_string(points.size()));
    } else {
      formation.points.clear();
      for (std::size_t i = 0; i < points.size(); ++i) {
        const auto p = readVec3(points[i], indexPath(r.field("points"), i), diag);
        formation.points.push_back(p.value_or(Eigen::Vector3d::Zero()));
      }
    }
  } else if (is_explicit && formation.points.empty()) {
    diag.add(r.field("points"), "required for shape: explicit (one [x, y, z] offset per agent)");
  }
  if (!is_explicit) formation.points.clear();
  r.finish();
  return formation;
}

void readAgents(MapReader& root, AgentsSpec& agents) {
  MapReader r(root.take("agents"), "agents", root.diag());
  r.integer("count", agents.count, NumberRange::integers(1, kMaxAgents));
  r.number("radius_m", agents.radius_m, NumberRange::upTo(5.0));
  r.vec3("start_center", agents.start_center);
  r.vec3("goal_center", agents.goal_center);
  agents.formation =
      readFormation(r.take("formation"), r.field("formation"), r.diag(), agents.formation);
  r.finish();
}

namespace {

constexpr int kMaxForestObstacles = 100000;  // obstacle_count, given or from density_per_m2

void readForest(const YAML::Node& node, const std::string& path, Diagnostics& diag,
                ForestSpec& forest) {
  MapReader r(node, path, diag);
  r.vec3("region_min", forest.region_min);
  r.vec3("region_max", forest.region_max);
  const bool has_count = r.has("obstacle_count");
  r.integer("obstacle_count", forest.obstacle_count, NumberRange::integers(0, kMaxForestObstacles));
  const YAML::Node density = r.take("density_per_m2");
  if (density.IsDefined()) {
    if (has_count) {
      diag.add(r.field("density_per_m2"), "give either obstacle_count or density_per_m2, not both");
    } else if (const auto d = readNumber(density, r.field("density_per_m2"),
                                         NumberRange::between(0.0, 10.0), diag)) {
      const Eigen::Vector3d extent = (forest.region_max - forest.region_min).cwiseMax(0.0);
      // In double first: a huge region must not overflow the count (the same cap as
      // obstacle_count's).
      const double count = std::round(*d * extent.x() * extent.y());
      if (!(count <= kMaxForestObstacles)) {
        diag.add(r.field("density_per_m2"),
                 "gives " + formatNumber(count) + " obstacles over the region's " +
                     formatNumber(extent.x() * extent.y()) + " m^2, above the cap of " +
                     std::to_string(kMaxForestObstacles));
      } else {
        forest.obstacle_count = static_cast<int>(count);
      }
    }
  }
  r.interval("radius_m", forest.radius_min_m, forest.radius_max_m, NumberRange::upTo(50.0));
  r.interval("height_m", forest.height_min_m, forest.height_max_m, NumberRange::upTo(1000.0));
  r.integer("ring_count", forest.ring_count, NumberRange::integers(0, 1000));
  r.seed("seed", forest.seed);
  r.number("resolution_m", forest.resolution_m, NumberRange::upTo(5.0));
  r.finish();
}

void readMap(const YAML::Node& node, const std::filesystem::path& base_dir, Diagnostics& diag,
             MapSpec& map) {
  MapReader r(node, "world.map", diag);
  r.choice("kind", map.kind, mapKindFromString, enumNames(MapKind::kEmpty));
  readForest(r.take("forest"), r.field("forest"), diag, map.forest);
  std::string file;
  r.text("octomap_file", file);
  if (!file.empty()) {
    const std::filesystem::path p(file);
    map.octomap_file = (p.is_absolute() ? p : base_dir / p).lexically_normal().string();
  }
  if (map.kind == MapKind::kOctomap && map.octomap_file.empty()) {
    diag.add(r.field("octomap_file"), "required when kind is octomap (path of a .bt file)");
  }
  r.finish();
}

}  // namespace

void readWorld(MapReader& root, const std::filesystem::path& base_dir, WorldSpec& world) {
  MapReader r(root.take("world"), "world", root.diag());
  readMap(r.take("map"), base_dir, r.diag(), world.map);
  MapReader clock(r.take("clock"), r.field("clock"), r.diag());
  clock.number("real_time_factor", world.clock.real_time_factor, NumberRange::upTo(100.0));
  clock.number("tick_hz", world.clock.tick_hz, NumberRange::upTo(1000.0));
  clock.number("broadcast_hz", world.clock.broadcast_hz, NumberRange::upTo(1000.0));
  clock.boolean("adaptive", world.clock.adaptive);
  clock.boolean("lockstep", world.clock.lockstep);
  clock.finish();
  r.number("tracking_noise_m", world.tracking_noise_m, NumberRange::between(0.0, 10.0));
  r.finish();
}

void readPlanner(MapReader& root, PlannerSpec& planner) {
  MapReader r(root.take("planner"), "planner", root.diag());
  r.choice("method", planner.method, plannerMethodFromString,
           enumNames(PlannerMethod::kLaplacianClique));
  // The planner's own name table decides which names exist, which must be whole numbers, and
  // (validateParams, over its defaults) which values are in range.
  planning::PlannerParams probe;
  for (const auto& name : plannerParameterNames()) {
    const YAML::Node node = r.take(name);
    if (!node.IsDefined()) continue;
    const auto value = readNumber(node, r.field(name), NumberRange::any(), r.diag());
    if (!value) continue;
    if (const Status set = planning::setPlannerParam(probe, name, *value); !set) {
      reportPlannerErrors(set.error().message, r.diag());
      continue;
    }
    planner.overrides[name] = *value;
  }
  if (!planner.overrides.empty()) {
    if (const Status valid = planning::validateParams(probe); !valid) {
      reportPlannerErrors(valid.error().message, r.diag());
    }
  }
  r.finish();
}

void readRecorder(MapReader& root, RecorderSpec& recorder) {
  MapReader r(root.take("recorder"), "recorder", root.diag());
  r.number("rate_hz", recorder.rate_hz, NumberRange::upTo(1000.0));
  r.finish();
}

}  // namespace flip::scenario::detail
