// report_measure: what `flip report` costs on a large run. Writes a run directory as the recorder
// would for N agents of rocket120's scenario (a random formation unless N = 120) over T sim seconds
// at R rows per second (positions flying the formation from start to goal with a wobble, metrics, a
// replan per agent every 0.5 s, network counters), then times flip_report's whole command on it
// (pages, data, assets) and reports the page's size. --browser 1 also opens the page in headless
// Chromium: load to ready, and the replay's frame rate while it plays (requestAnimationFrame
// callbacks per second). Prints one JSON line.
#include "bench_util.hpp"
#include "flip/report/browser.hpp"
#include "flip/report/figures.hpp"
#include "flip/report/report_command.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/sim_world/world_map.hpp"

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using flip::bench::Timings;

namespace {

void writeRun(const fs::path& dir, const flip::scenario::Scenario& s, double seconds, double rate) {
  fs::create_directories(dir);
  std::ofstream(dir / "scenario.yaml") << flip::scenario::toYaml(s);
  const auto places = flip::sim_world::placements(s);
  const Eigen::Matrix3Xd formation = (*places)[1].formation;
  const int n = static_cast<int>(formation.cols());
  std::ofstream metrics(dir / "metrics.csv"), positions(dir / "positions.csv"),
      planning(dir / "planning.csv"), network(dir / "network.csv");
  metrics << "sim_time_s,wall_s,status,agents,normal_agents,abnormal_agents,down_agents,"
             "colliding_agents,e_dist,e_dist_normal,laplacian,min_agent_distance_m,closest_first,"
             "closest_second,min_obstacle_clearance_m,min_clearance_agent,collisions_obstacle,"
             "collisions_agent,goal_x,goal_y,goal_z\n";
  positions << "sim_time_s,agent,x,y,z,vx,vy,vz,flags\n";
  planning << "sim_time_s,agent,seq,stamp_s,start_time_s,pieces,duration_s,status,iterations,"
              "plan_ms,ofps_ms,inliers,neighbours,age_s,latency_ms,after_start\n";
  network << "sim_time_s,participant,datagrams_received,datagrams_dropped,datagrams_delayed,"
             "delay_mean_ms,samples_accepted,samples_rejected\n";
  const Eigen::Vector3d start = s.agents.start_center, goal = s.agents.goal_center;
  const auto rows = static_cast<int>(seconds * rate);
  for (int k = 0; k <= rows; ++k) {
    const double t = k / rate, u = std::min(1.0, t / seconds);
    const Eigen::Vector3d centre = start + u * (goal - start);
    metrics << t << ",0,ok," << n << "," << n << ",0,0,0," << 0.05 * std::sin(t) + 0.06 << ","
            << 0.05 * std::sin(t) + 0.06 << ",0.001," << 1.2 + 0.2 * std::cos(t) << ",0,1,"
            << 0.5 + 0.3 * std::sin(0.3 * t) << ",0,0,0," << goal.x() << "," << goal.y() << ","
            << goal.z() << "\n";
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = centre + formation.col(i) +
                                0.1 * Eigen::Vector3d(std::sin(t + i), std::cos(2 * t + i), 0.0);
      positions << t << "," << i << "," << p.x() << "," << p.y() << "," << p.z() << ",1,0,0,0\n";
      if (k % static_cast<int>(std::max(1.0, rate / 2)) == 0) {
        planning << t << "," << i << "," << k << "," << t << "," << t << ",4,8,0,30,"
                 << 20 + 10 * std::sin(t + i) << ",0.5,100,100,0.01,3,1\n";
      }
    }
    if (k % static_cast<int>(std::max(1.0, rate / 2)) == 0) {
      for (int p = 0; p <= n; ++p)
        network << t << "," << p << "," << 100 * k << "," << k << ",0,0," << k << ",0\n";
    }
  }
  std::ofstream(dir / "events.jsonl") << "";
  std::ofstream(dir / "summary.json") << "{\"agents\": " << n << ", \"final\": true}\n";
}

std::uintmax_t fileBytes(const fs::path& f) {
  std::error_code ec;
  const auto n = fs::file_size(f, ec);
  return ec ? 0 : n;
}

}  // namespace

int main(int argc, char** argv) {
  flip::bench::Options opt(argc, argv, {"agents", "seconds", "rate", "repeats", "browser"});
  const long long agents = opt.integer("agents", 120, 3, 1000);
  const double seconds = opt.real("seconds", 60.0, 1.0, 3600.0);
  const double rate = opt.real("rate", 10.0, 1.0, 100.0);
  const long long repeats = opt.integer("repeats", 3, 1, 100);
  const bool browser = opt.integer("browser", 0, 0, 1) == 1;
  if (!opt.ok()) {
    std::fprintf(stderr, "report_measure: %s\n", opt.error().c_str());
    return 2;
  }
  // rocket120's scenario; other counts fly a random formation of the same spacing.
  std::vector<flip::scenario::Override> overrides = {
      *flip::scenario::parseOverride("agents.count=" + std::to_string(agents))};
  if (agents != 120)
    overrides.push_back(*flip::scenario::parseOverride("agents.formation.shape=random"));
  auto s = flip::scenario::loadScenario(
      std::string(FLIP_SCENARIO_DIR) + "/experiments/bases/rocket120.yaml", overrides);
  if (!s) {
    std::fprintf(stderr, "report_measure: %s\n", s.error().message.c_str());
    return 1;
  }
  char tmp[] = "/tmp/flip-report-measure-XXXXXX";
  if (mkdtemp(tmp) == nullptr) return 1;
  const fs::path dir = tmp;
  writeRun(dir / "run", *s, seconds, rate);

  auto parsed = flip::report::parseReportCommandLine(
      {(dir / "run").string(), "--out", (dir / "report").string()});
  const auto& options = std::get<flip::report::ReportOptions>(*parsed);
  Timings wall;
  for (long long r = 0; r < repeats; ++r) {
    std::ostringstream out, err;
    const auto t0 = Timings::Clock::now();
    if (flip::report::runReportCommand(options, out, err) != 0) {
      std::fprintf(stderr, "report_measure: %s", err.str().c_str());
      return 1;
    }
    wall.add(Timings::Clock::now() - t0);
  }
  flip::bench::JsonLine line;
  line.add("bench", std::string("report"))
      .add("agents", agents)
      .add("sim_s", seconds)
      .add("rows_per_s", rate)
      .add("positions_csv_mib", fileBytes(dir / "run" / "positions.csv") / 1048576.0)
      .add("report_s_min", wall.min() / 1000.0)
      .add("report_s_max", wall.max() / 1000.0)
      .add("page_mib", (fileBytes(dir / "report" / "index.html") +
                        fileBytes(dir / "report" / "index.data.js")) /
                           1048576.0);
  if (browser) {
    auto b = flip::report::Browser::launch({});
    if (!b) {
      std::fprintf(stderr, "report_measure: %s\n", b.error().message.c_str());
      return 1;
    }
    const auto t0 = Timings::Clock::now();
    if (auto st = flip::report::openReportPage(*b, dir / "report" / "index.html", 120.0); !st) {
      std::fprintf(stderr, "report_measure: %s\n", st.error().message.c_str());
      return 1;
    }
    const double load_s = std::chrono::duration<double>(Timings::Clock::now() - t0).count();
    auto fps = b->evaluate(
        "new Promise(done => { flipReplay.play(); let n = 0; const t0 = performance.now();"
        " const tick = () => { n++; if (performance.now() - t0 < 3000) requestAnimationFrame(tick);"
        " else { flipReplay.pause(); done(n / ((performance.now() - t0) / 1000)); } };"
        " requestAnimationFrame(tick); })");
    // The cost of one frame without the display's pacing: frames drawn back to back, each waited
    // for.
    auto bench = b->evaluate("flipReplay.benchmark(100)");
    const auto number = [](const flip::Result<nlohmann::json>& r, const char* key) {
      return r && r->is_object() && (*r)[key].is_number() ? (*r)[key].get<double>() : -1.0;
    };
    line.add("browser_load_s", load_s)
        .add("replay_fps", fps && fps->is_number() ? fps->get<double>() : -1.0)
        .add("replay_ms_per_frame", number(bench, "ms_per_frame"))
        .add("replay_cpu_ms_per_frame", number(bench, "cpu_ms_per_frame"));
  }
  line.print();
  fs::remove_all(dir);
  return 0;
}
