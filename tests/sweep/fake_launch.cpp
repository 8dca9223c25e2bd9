// Stand-in for flip_launch in the sweep tests: takes `run BASE --set k=v ... --out DIR --quiet
// [--timeout S]` and acts by the run's agents.count, so a test chooses each run's fate with an
// ordinary scenario key: 1 completes (summary.json with goal = seed % 3 of 2 normal agents), 2
// exits 1 (a crash), 3 exits 3 (timed out), 4 hangs and ignores SIGTERM (the watchdog's case), 5
// exits 0 without a summary, anything else completes after sleeping agents.count / 10 s. Writes
// its pid to DIR/fake.pid first and its arguments to DIR/args.txt.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::filesystem::path out;
  int count = 1;
  long long seed = 0;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--out") out = args[i + 1];
    if (args[i] == "--set" && args[i + 1].rfind("agents.count=", 0) == 0) {
      count = std::atoi(args[i + 1].c_str() + 13);
    }
    if (args[i] == "--set" && args[i + 1].rfind("seed=", 0) == 0) {
      seed = std::atoll(args[i + 1].c_str() + 5);
    }
  }
  if (args.empty() || args[0] != "run" || out.empty()) return 2;
  std::filesystem::create_directories(out);
  std::ofstream(out / "fake.pid") << getpid() << "\n";
  std::ofstream list(out / "args.txt");
  for (const std::string& a : args) list << a << "\n";
  list.close();
  std::printf("fake flip_launch: agents.count %d seed %lld\n", count, seed);
  std::fflush(stdout);
  switch (count) {
    case 2:
      return 1;
    case 3:
      return 3;
    case 4:
      signal(SIGTERM, SIG_IGN);
      for (;;) pause();
    case 5:
      return 0;
    default:
      break;
  }
  if (count > 5) std::this_thread::sleep_for(std::chrono::milliseconds(100 * count));
  std::ofstream(out / "summary.json")
      << "{\"final\": true, \"agents\": 2, \"normal_agents\": 2, \"agents_reached_goal\": "
      << seed % 3 << ", \"collisions_obstacle\": 0, \"collisions_agent\": " << seed % 2
      << ", \"e_dist_normal_mean\": " << 0.1 * static_cast<double>(seed)
      << ", \"t_plan_mean_ms\": 2.5, \"messages_dropped\": " << 10 * seed
      << ", \"real_time_factor\": 1.0, \"impair_from\": \"discovery\"}\n";
  return 0;
}
