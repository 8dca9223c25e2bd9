// Test stand-in for flip_world, flip_recorder and flip_agent: checks the argument contract of
// docs/processes.md, writes ready.json / progress.json / summary.json like the real processes, and
// misbehaves on demand through FLIP_FAKE_* environment variables (see supervisor_test.cpp).
#include "flip/scenario/loader.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onTerm(int) { g_stop = 1; }

std::string env(const char* name, const char* fallback = "") {
  const char* v = std::getenv(name);
  return v != nullptr ? v : fallback;
}
double envSeconds(const char* name, double fallback) {
  const std::string v = env(name);
  return v.empty() ? fallback : std::stod(v);
}
// A name list like "agent_001,world" or "*".
bool listed(const char* name, const std::string& who) {
  const std::string list = "," + env(name) + ",";
  return list == ",*," || list.find("," + who + ",") != std::string::npos;
}

void writeAtomically(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = path.string() + ".tmp";
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, path);
}

void sleepS(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, run_dir;
  int domain = -1, index = -1, agent_id = -1;
  bool rejoin = false;
  bool resume = false;
  int args = argc;
  if (args > 1 && std::string(argv[args - 1]) == "--rejoin") {  // flip_agent's only flag, last
    rejoin = true;
    --args;
  } else if (args > 1 && std::string(argv[args - 1]) == "--resume") {  // world and recorder
    resume = true;
    --args;
  }
  for (int i = 1; i + 1 < args; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--scenario") {
      scenario_path = value;
    } else if (key == "--domain") {
      domain = std::stoi(value);
    } else if (key == "--index") {
      index = std::stoi(value);
    } else if (key == "--run-dir") {
      run_dir = value;
    } else if (key == "--agent-id") {
      agent_id = std::stoi(value);
    } else {
      return 64;
    }
  }
  if (args % 2 != 1 || scenario_path.empty() || run_dir.empty() || domain < 0 || index < 0) {
    return 64;
  }
  const auto scenario = flip::scenario::loadScenario(scenario_path);
  if (!scenario) return 65;
  // Indices of protocol::RunLayout: agents 0..N-1, world N, recorder N + 1.
  const int n = scenario->agents.count;
  const bool is_agent = index < n;
  if (index > n + 1 || is_agent != (agent_id >= 0) || (is_agent && agent_id != index)) return 64;
  if (rejoin && !is_agent) return 64;
  if (resume && index != n + 1 && index != n) return 64;  // the world's and the recorder's

  char name[32];
  if (is_agent) std::snprintf(name, sizeof(name), "agent_%03d", agent_id);
  const std::string role = index == n ? "world" : index == n + 1 ? "recorder" : name;
  const std::filesystem::path dir(run_dir);
  // A restarted recorder gets its own pid file, so the survivor check sees both incarnations.
  const std::string who = resume ? role + "." + std::to_string(getpid()) : role;
  std::filesystem::create_directories(dir / "pids");
  writeAtomically(dir / "pids" / (who + ".pid"), std::to_string(getpid()) + "\n");
  std::printf("%s: domain %d index %d%s%s\n", who.c_str(), domain, index, rejoin ? " rejoin" : "",
              resume ? " resume" : "");
  std::fflush(stdout);

  std::signal(SIGTERM, listed("FLIP_FAKE_IGNORE_TERM", who) ? SIG_IGN : onTerm);
  if (is_agent && env("FLIP_FAKE_GRANDCHILD") == "1") {
    const pid_t child = fork();
    if (child == 0) {
      for (;;) pause();
    }
    writeAtomically(dir / "pids" / (who + "_child.pid"), std::to_string(child) + "\n");
  }
  const bool crash = listed("FLIP_FAKE_CRASH", who);
  const double crash_after = envSeconds("FLIP_FAKE_CRASH_AFTER_S", 0.2);
  const double ready_after = envSeconds("FLIP_FAKE_READY_DELAY_S", 0.2);
  const double world_run = envSeconds("FLIP_FAKE_WORLD_RUN_S", 1.0);
  const auto start = std::chrono::steady_clock::now();
  bool ready = false;
  for (;;) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (crash && t >= crash_after) {
      if (env("FLIP_FAKE_CRASH_HOW") == "exit") return 3;
      const rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);
      std::abort();
    }
    if (role == "world") {
      if (!ready && t >= ready_after) {
        writeAtomically(dir / "ready.json",
                        "{\"agents_matched\": " + std::to_string(scenario->agents.count) + "}\n");
        ready = true;
      }
      if (g_stop || t >= ready_after + world_run) return 0;
    } else if (role == "recorder") {
      // Sim time is wall time since the world wrote its pid file, so that a restarted recorder
      // continues the clock.
      std::error_code ec;
      const auto world_at = std::filesystem::last_write_time(dir / "pids" / "world.pid", ec);
      const double sim = ec ? t
                            : std::chrono::duration<double>(
                                  std::filesystem::file_time_type::clock::now() - world_at)
                                  .count();
      writeAtomically(dir / "progress.json",
                      "{\"started\": true, \"sim_time_s\": " + std::to_string(sim) +
                          ", \"real_time_factor\": 1.0, \"e_dist\": 0.25, \"collisions\": 0}\n");
      if (g_stop) {
        writeAtomically(dir / "summary.json",
                        "{\"agents\": " + std::to_string(scenario->agents.count) +
                            ", \"agents_reached_goal\": " + std::to_string(scenario->agents.count) +
                            ", \"e_dist_mean\": 0.25, \"processes_crashed\": 0}\n");
        return 0;
      }
    } else if (g_stop) {
      return 0;
    }
    sleepS(0.02);
  }
}
