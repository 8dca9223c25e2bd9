// recorder_measure: thread CPU time of the recorder's work per ground-truth sample (the metrics
// alone, with and without clearance, and a whole Recorder row with its file lines), for a cube
// formation of N agents flying through a seeded forest. Prints one JSON line.
#include "flip/recorder/recorder.hpp"
#include "flip/scenario/formation.hpp"
#include "flip/world/forest.hpp"
#include "flip/world/map_io.hpp"

#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

namespace {

double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The swarm centred at x (m) along the flight; every agent wobbles a little so no two samples
// are alike.
flip::protocol::GroundTruth sampleAt(const Eigen::Matrix3Xd& desired, double x, double t) {
  flip::protocol::GroundTruth g;
  g.sim_time = t;
  for (int i = 0; i < desired.cols(); ++i) {
    flip::protocol::AgentState a;
    a.id = static_cast<uint32_t>(i);
    a.position = Eigen::Vector3d(x, 0.0, 2.5) + desired.col(i) +
                 0.1 * Eigen::Vector3d(std::sin(t + i), std::cos(2 * t + i), std::sin(3 * t - i));
    g.agents.push_back(a);
  }
  return g;
}

// The smoke20 forest stretched to the swarm's width: 30 m of flight through it.
flip::world::Forest makeForest() {
  flip::world::ForestParams forest;
  forest.region = flip::world::Aabb{Eigen::Vector3d(8, -12, 0), Eigen::Vector3d(22, 12, 8)};
  forest.cylinder_count = 40;
  forest.radius_min_m = 0.25;
  forest.radius_max_m = 0.4;
  forest.height_min_m = 6.0;
  forest.height_max_m = 8.0;
  forest.seed = 20;
  return flip::world::generateForest(forest);
}

// ms of thread CPU per SampleEvaluator::evaluate, and a checksum that keeps the work alive.
std::pair<double, double> timeEvaluator(const Eigen::Matrix3Xd& desired,
                                        std::shared_ptr<const flip::world::CollisionWorld> world,
                                        bool clearance, int samples) {
  flip::recorder::SampleMetricsParams params;
  params.compute_clearance = clearance;
  flip::recorder::SampleEvaluator evaluator(params);
  evaluator.setDesired(desired);
  evaluator.setObstacles(std::move(world));
  double cpu = 0.0;
  double checksum = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double t = 0.1 * k;
    const auto g = sampleAt(desired, 30.0 * k / samples, t);
    const double c0 = threadCpuS();
    const flip::recorder::SampleMetrics m = evaluator.evaluate(g);
    cpu += threadCpuS() - c0;
    checksum += m.e_dist.value + m.min_agent_distance_m;
  }
  return {1e3 * cpu / samples, checksum};
}

// ms of thread CPU per sample of a whole Recorder (clock, ground truth, tick): one row of
// metrics and N position lines per sample at 10 Hz sim and real time. Negative on error.
double timeRecorder(const Eigen::Matrix3Xd& desired, const octomap::OcTree& tree, int samples) {
  char dir_template[] = "/tmp/flip_recorder_measure_XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (dir == nullptr) return -1.0;
  flip::recorder::RecorderParams params;
  params.run_dir = dir;
  params.summary_period_s = 0.0;
  auto recorder = flip::recorder::Recorder::create(params, Eigen::Vector3d(30, 0, 2.5), desired);
  if (!recorder) return -1.0;
  flip::recorder::Recorder& r = **recorder;
  flip::protocol::ObstacleMap message;
  const std::string bytes = flip::world::serializeOctree(tree);
  message.octomap_binary.assign(bytes.begin(), bytes.end());
  if (!r.onMap(message)) return -1.0;
  flip::protocol::ClockTick tick;
  tick.running = true;
  tick.step = 0.1;
  double cpu = 0.0;
  for (int k = 1; k <= samples; ++k) {
    tick.sim_time = 0.1 * k;
    const auto g = sampleAt(desired, 30.0 * k / samples, tick.sim_time);
    const double c0 = threadCpuS();
    r.onClock(tick, tick.sim_time);
    r.onGroundTruth(g, tick.sim_time);
    (void)r.tick(tick.sim_time);
    cpu += threadCpuS() - c0;
  }
  const bool complete = r.rows() == samples && r.finish(0.1 * samples).ok();
  recorder = flip::Error{"done"};
  std::filesystem::remove_all(dir);
  return complete ? 1e3 * cpu / samples : -1.0;
}

}  // namespace

int main(int argc, char** argv) {
  int agents = 120;
  int samples = 300;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--agents") agents = std::atoi(argv[i + 1]);
    if (key == "--samples") samples = std::atoi(argv[i + 1]);
  }
  if (agents < 3 || samples < 1) {
    std::fputs("usage: recorder_measure [--agents N >= 3] [--samples K >= 1]\n", stderr);
    return 2;
  }
  const auto desired = flip::scenario::desiredFormation(flip::scenario::FormationSpec{}, agents);
  if (!desired) {
    std::fprintf(stderr, "%s\n", desired.error().message.c_str());
    return 1;
  }
  const flip::world::Forest map = makeForest();
  auto world = std::make_shared<const flip::world::CollisionWorld>(map.tree);
  const auto [full_ms, sum_full] = timeEvaluator(*desired, world, true, samples);
  const auto [bare_ms, sum_bare] = timeEvaluator(*desired, world, false, samples);
  const double row_ms = timeRecorder(*desired, *map.tree, samples);
  if (row_ms < 0.0) {
    std::fputs("recorder_measure: the Recorder run failed\n", stderr);
    return 1;
  }
  std::printf(
      "{\"agents\": %d, \"samples\": %d, \"evaluate_ms\": %.3f, "
      "\"evaluate_no_clearance_ms\": %.3f, \"recorder_row_ms\": %.3f, "
      "\"checksum\": %.6g}\n",
      agents, samples, full_ms, bare_ms, row_ms, sum_full + sum_bare);
  return 0;
}
