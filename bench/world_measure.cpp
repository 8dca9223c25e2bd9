// world_measure: times and memory of the world model for docs/world.md (a tool, not a test).
//   world_measure esdf --resolution R [--seed S]       forest + ESDF build on a 40 x 20 x 5 m map
//   world_measure agent-map --resolution R             an agent's share: bytes -> tree -> ESDF
//     (both take --length L --width W --height H, default 40 20 5)
//   world_measure collision --agents N [--ticks K] [--max-clearance M]   checkSwarm cost per tick
// Each prints one JSON line. Times are this thread's CPU time (the 2 cores are shared, so wall
// time mostly measures the neighbours); esdf_build_ms is also given as wall time.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "flip/world/collision.hpp"
#include "flip/world/esdf.hpp"
#include "flip/world/forest.hpp"
#include "flip/world/map_io.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using flip::world::Aabb;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// This thread's CPU time (us): unlike wall time it does not count time the 2 shared cores spent
// on other processes.
double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

long procStatusKib(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(std::strlen(field)));
  }
  return -1;
}

double argDouble(int argc, char** argv, const char* name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return std::atof(argv[i + 1]);
  }
  return fallback;
}

struct MapSize {
  double length = 40.0;  // x (m)
  double width = 20.0;   // y (m)
  double height = 5.0;   // z (m)
  Aabb box() const {
    return Aabb{Eigen::Vector3d(-0.5 * length, -0.5 * width, 0.0),
                Eigen::Vector3d(0.5 * length, 0.5 * width, height)};
  }
};

// The measurement map: floor-to-ceiling trunks at the anchors' density (0.12 per m^2), 20 hoops,
// 3 m free strips at both ends for start and goal.
flip::world::ForestParams measureForest(const MapSize& size, std::uint64_t seed) {
  flip::world::ForestParams p;
  p.region = size.box();
  p.cylinder_density_per_m2 = 0.12;
  p.floor_to_ceiling = true;
  p.ring_count = 20;
  p.ring_center_z_max_m = size.height - 1.0;
  const Aabb box = size.box();
  p.keep_out = {Aabb{box.min, Eigen::Vector3d(box.min.x() + 3.0, box.max.y(), box.max.z())},
                Aabb{Eigen::Vector3d(box.max.x() - 3.0, box.min.y(), box.min.z()), box.max}};
  p.seed = seed;
  return p;
}

flip::world::EsdfParams esdfParams(const MapSize& size, double resolution) {
  flip::world::EsdfParams params;
  params.bounds = size.box();
  params.resolution_m = resolution;
  params.floor_enabled = true;
  params.ceiling_enabled = true;
  params.ceiling_z_m = size.height;
  return params;
}

int measureEsdf(const MapSize& size, double resolution, std::uint64_t seed) {
  const long rss_start = procStatusKib("VmRSS:");
  const double forest_cpu0 = threadCpuUs();
  const flip::world::Forest forest = flip::world::generateForest(measureForest(size, seed));
  const double forest_ms = (threadCpuUs() - forest_cpu0) * 1e-3;
  if (forest.tree == nullptr) return 1;
  const std::size_t bt_bytes = flip::world::serializeOctree(*forest.tree).size();
  const long rss_tree = procStatusKib("VmRSS:");

  const auto t0 = Clock::now();
  const double cpu0 = threadCpuUs();
  const flip::world::EsdfBuild build =
      flip::world::EsdfMap::build(*forest.tree, esdfParams(size, resolution));
  const double esdf_ms = msSince(t0);
  const double esdf_cpu_ms = (threadCpuUs() - cpu0) * 1e-3;
  if (build.status != flip::world::EsdfStatus::kOk) {
    std::printf("{\"error\":\"%s\"}\n", flip::world::toString(build.status));
    return 1;
  }
  const long rss_esdf = procStatusKib("VmRSS:");

  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> queries(200000);
  for (auto& q : queries) {
    const Eigen::Vector3d u(flip::world::uniform01(rng()), flip::world::uniform01(rng()),
                            flip::world::uniform01(rng()));
    q = size.box().min + u.cwiseProduct(size.box().extent());
  }
  Eigen::Vector3d grad;
  double sink = 0.0;
  const double query_cpu0 = threadCpuUs();
  for (const auto& q : queries) sink += build.map->distance(q, &grad) + grad.x();
  const double query_ns = (threadCpuUs() - query_cpu0) * 1e3 / static_cast<double>(queries.size());

  const Eigen::Vector3i n = build.map->size();
  std::printf(
      "{\"resolution_m\":%.3f,\"cells\":[%d,%d,%d],\"esdf_bytes\":%zu,\"esdf_mib\":%.2f,"
      "\"esdf_build_ms\":%.1f,\"esdf_build_cpu_ms\":%.1f,"
      "\"query_cpu_ns\":%.1f,\"forest_cpu_ms\":%.1f,\"cylinders\":%zu,\"rings\":%zu,\"octree_"
      "leaves\":%zu,"
      "\"octree_bytes\":%zu,\"bt_bytes\":%zu,\"rss_start_kib\":%ld,\"rss_with_tree_kib\":%ld,"
      "\"rss_with_esdf_kib\":%ld,\"peak_rss_kib\":%ld,\"checksum\":%.3f}\n",
      resolution, n.x(), n.y(), n.z(), build.map->memoryBytes(),
      build.map->memoryBytes() / 1048576.0, esdf_ms, esdf_cpu_ms, query_ns, forest_ms,
      forest.obstacles.cylinders.size(), forest.obstacles.rings.size(),
      forest.tree->getNumLeafNodes(), forest.tree->memoryUsage(), bt_bytes, rss_start, rss_tree,
      rss_esdf, procStatusKib("VmHWM:"), sink);
  return 0;
}

// What an agent process holds: the map arrives as bytes, the ESDF is built, the tree dropped.
int measureAgentMap(const MapSize& size, double resolution, std::uint64_t seed) {
  std::string bytes =
      flip::world::serializeOctree(*flip::world::generateForest(measureForest(size, seed)).tree);
  malloc_trim(0);
  const long rss_before = procStatusKib("VmRSS:");
  const double cpu0 = threadCpuUs();
  auto tree = flip::world::deserializeOctree(bytes, "map bytes");
  if (!tree.ok()) return 1;
  const flip::world::EsdfBuild build =
      flip::world::EsdfMap::build(**tree, esdfParams(size, resolution));
  const double ms = (threadCpuUs() - cpu0) * 1e-3;
  if (build.status != flip::world::EsdfStatus::kOk) return 1;
  tree.value().reset();
  malloc_trim(0);
  const long rss_after = procStatusKib("VmRSS:");
  std::printf(
      "{\"map_m\":[%.1f,%.1f,%.1f],\"resolution_m\":%.3f,\"bt_bytes\":%zu,\"esdf_bytes\":%zu,"
      "\"esdf_mib\":%.2f,\"receive_and_build_cpu_ms\":%.1f,\"rss_before_kib\":%ld,\"rss_after_"
      "kib\":%"
      "ld,"
      "\"rss_growth_kib\":%ld,\"peak_rss_kib\":%ld}\n",
      size.length, size.width, size.height, resolution, bytes.size(), build.map->memoryBytes(),
      build.map->memoryBytes() / 1048576.0, ms, rss_before, rss_after, rss_after - rss_before,
      procStatusKib("VmHWM:"));
  return 0;
}

int measureCollision(int agents, int ticks, double max_clearance, std::uint64_t seed) {
  const flip::world::Forest forest = flip::world::generateForest(measureForest(MapSize{}, seed));
  const flip::world::CollisionWorld world(forest.tree);
  // A swarm in a 1 m lattice block flying along +x through the forest, 0.05 m per tick.
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(agents))));
  std::vector<Eigen::Vector3d> base;
  for (int i = 0; i < agents; ++i) {
    const int column = i % side;
    const int row = (i / side) % side;
    const int layer = i / (side * side);
    base.emplace_back(-16.0 + column, -0.5 * side + row, 1.0 + 0.8 * layer);
  }
  flip::world::SwarmCheckParams params;
  params.max_clearance_m = max_clearance;
  std::vector<double> full_us, pairs_us, collide_only_us;
  std::size_t hits = 0;
  for (int t = 0; t < ticks; ++t) {
    std::vector<Eigen::Vector3d> positions = base;
    for (auto& p : positions) p.x() += 0.05 * t;
    double t0 = threadCpuUs();
    const flip::world::SwarmCheck check = world.checkSwarm(positions, params);
    full_us.push_back(threadCpuUs() - t0);
    hits += check.obstacle_collisions.size() + check.colliding_pairs.size();
    t0 = threadCpuUs();
    const flip::world::AgentPairCheck pairs =
        flip::world::checkAgentPairs(positions, params.agent_radius_m);
    pairs_us.push_back(threadCpuUs() - t0);
    hits += pairs.colliding.size();
    flip::world::SwarmCheckParams collide_only = params;
    collide_only.compute_clearance = false;
    t0 = threadCpuUs();
    hits += world.checkSwarm(positions, collide_only).obstacle_collisions.size();
    collide_only_us.push_back(threadCpuUs() - t0);
  }
  const auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  const auto max = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end());
  };
  const auto argmax = [](const std::vector<double>& v) {
    return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
  };
  std::printf(
      "{\"agents\":%d,\"ticks\":%d,\"max_clearance_m\":%g,\"check_swarm_mean_us\":%.1f,\"check_"
      "swarm_max_us\":%.1f,"
      "\"check_swarm_max_tick\":%d,\"pairs_only_mean_us\":%.2f,\"collide_only_mean_us\":%.1f,"
      "\"collide_only_max_us\":%.1f,"
      "\"hits\":%zu}\n",
      agents, ticks, max_clearance, mean(full_us), max(full_us), argmax(full_us), mean(pairs_us),
      mean(collide_only_us), max(collide_only_us), hits);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: world_measure esdf|agent-map [--resolution R] [--length L --width W "
        "--height H] [--seed S]\n"
        "       world_measure collision --agents N [--ticks K] [--max-clearance M] [--seed S]\n");
    return 2;
  }
  const auto seed = static_cast<std::uint64_t>(argDouble(argc, argv, "--seed", 1.0));
  MapSize size;
  size.length = argDouble(argc, argv, "--length", size.length);
  size.width = argDouble(argc, argv, "--width", size.width);
  size.height = argDouble(argc, argv, "--height", size.height);
  const double resolution = argDouble(argc, argv, "--resolution", 0.2);
  if (std::strcmp(argv[1], "esdf") == 0) return measureEsdf(size, resolution, seed);
  if (std::strcmp(argv[1], "agent-map") == 0) return measureAgentMap(size, resolution, seed);
  if (std::strcmp(argv[1], "collision") == 0) {
    return measureCollision(static_cast<int>(argDouble(argc, argv, "--agents", 20)),
                            static_cast<int>(argDouble(argc, argv, "--ticks", 200)),
                            argDouble(argc, argv, "--max-clearance", 2.0), seed);
  }
  std::fprintf(stderr, "world_measure: unknown command '%s'\n", argv[1]);
  return 2;
}
