// The probe's parent: spawns the children at once in their own process group, samples their CPU
// and memory in /proc during the window, reaps (or kills, by PID) them, aggregates the results.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <thread>
#include <vector>

#include "probe.hpp"

extern char** environ;

namespace flip::tools {
namespace {

std::atomic<bool> g_interrupted{false};

std::vector<std::string> childArgs(const ProbeOptions& o, const std::string& self, uint32_t index,
                                   const std::string& out_file) {
  std::vector<std::string> a = {self,
                                "child",
                                "--index",
                                std::to_string(index),
                                "--procs",
                                std::to_string(o.procs),
                                "--rate",
                                std::to_string(o.rate_hz),
                                "--domain",
                                std::to_string(o.domain),
                                "--pieces",
                                std::to_string(o.pieces),
                                "--t0-ns",
                                std::to_string(o.t0_ns),
                                "--window-start-ns",
                                std::to_string(o.window_start_ns),
                                "--window-end-ns",
                                std::to_string(o.window_end_ns),
                                "--out-file",
                                out_file,
                                "--loss",
                                std::to_string(o.loss),
                                "--latency-ms",
                                std::to_string(o.latency_ms),
                                "--jitter-ms",
                                std::to_string(o.jitter_ms)};
  if (!o.profile.empty()) {
    a.insert(a.end(), {"--profile", o.profile});
  }
  return a;
}

pid_t spawnChild(const std::vector<std::string>& args, pid_t group, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, group);
  std::vector<char*> argv;
  for (const std::string& s : args) {
    argv.push_back(const_cast<char*>(s.c_str()));
  }
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ) != 0) {
    pid = -1;
  }
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return pid;
}

// utime + stime of a process in clock ticks, or -1 if it is gone.
long cpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t end = text.rfind(')');
  if (end == std::string::npos) {
    return -1;
  }
  std::istringstream fields(text.substr(end + 2));
  std::string f;
  long utime = 0;
  long stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    utime = i == 14 ? std::stol(f) : utime;
    stime = i == 15 ? std::stol(f) : stime;
  }
  return utime + stime;
}

// {busy, total} jiffies of the whole machine.
std::pair<long, long> systemTicks() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  in >> cpu;
  long v = 0;
  long total = 0;
  long idle = 0;
  for (int i = 0; i < 8 && in >> v; ++i) {
    total += v;
    idle += (i == 3 || i == 4) ? v : 0;
  }
  return {total - idle, total};
}

// kB value of `key` in /proc/<pid>/<file>, or -1.
long procKb(pid_t pid, const std::string& file, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/" + file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      return std::stol(line.substr(key.size()));
    }
  }
  return -1;
}

double percentile(std::vector<float>& v, double q) {
  if (v.empty()) {
    return -1.0;
  }
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void sleepUntilNs(int64_t t) {
  while (!g_interrupted && wallNowNs() < t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

std::string parseProbeOptions(int argc, char** argv, ProbeOptions& o) {
  if (argc < 2) {
    return "";
  }
  const std::string role = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const std::string v = argv[i + 1];
    if (k == "--procs")
      o.procs = static_cast<uint32_t>(std::stoul(v));
    else if (k == "--rate")
      o.rate_hz = std::stod(v);
    else if (k == "--warmup")
      o.warmup_s = std::stod(v);
    else if (k == "--window")
      o.window_s = std::stod(v);
    else if (k == "--domain")
      o.domain = static_cast<uint32_t>(std::stoul(v));
    else if (k == "--pieces")
      o.pieces = std::stoi(v);
    else if (k == "--profile")
      o.profile = v;
    else if (k == "--loss")
      o.loss = std::stod(v);
    else if (k == "--latency-ms")
      o.latency_ms = std::stod(v);
    else if (k == "--jitter-ms")
      o.jitter_ms = std::stod(v);
    else if (k == "--out-dir")
      o.out_dir = v;
    else if (k == "--label")
      o.label = v;
    else if (k == "--batch")
      o.batch = static_cast<uint32_t>(std::stoul(v));
    else if (k == "--batch-gap")
      o.batch_gap_s = std::stod(v);
    else if (k == "--index")
      o.index = static_cast<uint32_t>(std::stoul(v));
    else if (k == "--t0-ns")
      o.t0_ns = std::stoll(v);
    else if (k == "--window-start-ns")
      o.window_start_ns = std::stoll(v);
    else if (k == "--window-end-ns")
      o.window_end_ns = std::stoll(v);
    else if (k == "--out-file")
      o.out_file = v;
    else
      return "";
  }
  if ((argc - 2) % 2 != 0 || o.procs < 2 || o.rate_hz <= 0.0 || o.pieces < 1) {
    return "";
  }
  return (role == "run" || role == "child") ? role : "";
}

namespace {

struct WindowSample {
  double cpu_ticks = 0.0;  // children's utime + stime during the window
  std::pair<long, long> sys0{0, 0};
  std::pair<long, long> sys1{0, 0};
  std::vector<long> rss_kb;
  std::vector<long> pss_kb;
  std::vector<long> threads;
};

double busyPct(const std::pair<long, long>& a, const std::pair<long, long>& b) {
  return 100.0 * static_cast<double>(b.first - a.first) /
         static_cast<double>(std::max(1L, b.second - a.second));
}

double mean(const std::vector<long>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// All children in one process group (the first child's), in batches if asked.
std::vector<pid_t> spawnAll(const ProbeOptions& o, const std::string& self,
                            const std::string& dir) {
  std::vector<pid_t> pids;
  for (uint32_t i = 0; i < o.procs && !g_interrupted; ++i) {
    if (o.batch > 0 && i > 0 && i % o.batch == 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(o.batch_gap_s));
    }
    const std::string base = dir + "/child_" + std::to_string(i);
    const pid_t pid = spawnChild(childArgs(o, self, i, base + ".json"),
                                 pids.empty() ? 0 : pids.front(), base + ".log");
    if (pid > 0) {
      pids.push_back(pid);
    }
  }
  return pids;
}

WindowSample sampleWindow(const ProbeOptions& o, const std::vector<pid_t>& pids) {
  WindowSample w;
  sleepUntilNs(o.window_start_ns);
  std::vector<long> cpu0(pids.size());
  std::transform(pids.begin(), pids.end(), cpu0.begin(), cpuTicks);
  w.sys0 = systemTicks();
  sleepUntilNs(o.window_start_ns + static_cast<int64_t>(o.window_s * 0.5e9));
  for (pid_t pid : pids) {
    w.rss_kb.push_back(procKb(pid, "status", "VmRSS:"));
    w.threads.push_back(procKb(pid, "status", "Threads:"));
    w.pss_kb.push_back(procKb(pid, "smaps_rollup", "Pss:"));
  }
  sleepUntilNs(o.window_end_ns);
  w.sys1 = systemTicks();
  for (size_t i = 0; i < pids.size(); ++i) {
    const long end = cpuTicks(pids[i]);
    w.cpu_ticks += (end >= 0 && cpu0[i] >= 0) ? static_cast<double>(end - cpu0[i]) : 0.0;
  }
  return w;
}

// Reaps every child; after the deadline (or an interrupt) kills the rest one PID at a time.
// Returns how many did not exit with status 0.
int reapAll(const ProbeOptions& o, const std::vector<pid_t>& pids) {
  int crashed = 0;
  std::vector<bool> reaped(pids.size(), false);
  const int64_t deadline = o.window_end_ns + 60'000'000'000;
  for (size_t left = pids.size(); left > 0;) {
    const bool late = g_interrupted || wallNowNs() > deadline;
    for (size_t i = 0; i < pids.size(); ++i) {
      if (reaped[i]) {
        continue;
      }
      if (late) {
        kill(pids[i], SIGKILL);
      }
      int status = 0;
      if (waitpid(pids[i], &status, late ? 0 : WNOHANG) == pids[i]) {
        reaped[i] = true;
        --left;
        crashed += (WIFEXITED(status) && WEXITSTATUS(status) == 0) ? 0 : 1;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return crashed;
}

// Matching, delivery and latency from the children's reports.
nlohmann::json aggregate(const ProbeOptions& o, const std::string& dir) {
  uint32_t matched = 0;
  double matched_max = 0.0;
  double started_max = 0.0;
  double created_max = 0.0;
  double tx = 0.0;
  double rx = 0.0;
  uint64_t dropped = 0;
  std::vector<float> latencies;
  for (uint32_t i = 0; i < o.procs; ++i) {
    std::ifstream in(dir + "/child_" + std::to_string(i) + ".json");
    nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
    if (r.is_discarded() || !r.contains("tx")) {
      continue;
    }
    if (r["matched_s"].get<double>() >= 0.0) {
      ++matched;
      matched_max = std::max(matched_max, r["matched_s"].get<double>());
    }
    started_max = std::max(started_max, r["started_s"].get<double>());
    created_max = std::max(created_max, r["created_s"].get<double>());
    tx += r["tx"].get<double>();
    rx += r["rx"].get<double>();
    dropped += r["dropped"].get<uint64_t>();
    const auto l = r["latency_ms"].get<std::vector<float>>();
    latencies.insert(latencies.end(), l.begin(), l.end());
  }
  return {{"matched", matched},
          {"all_matched_after_s", matched == o.procs ? matched_max : -1.0},
          {"last_started_s", started_max},
          {"last_participant_created_s", created_max},
          {"latency_ms_p50", percentile(latencies, 0.5)},
          {"latency_ms_p99", percentile(latencies, 0.99)},
          {"delivery", tx > 0.0 ? rx / (tx * (o.procs - 1)) : 0.0},
          {"emulator_dropped", dropped}};
}

void removeResults(const ProbeOptions& o, const std::string& dir) {
  for (uint32_t i = 0; i < o.procs; ++i) {
    for (const char* ext : {".json", ".log"}) {
      std::remove((dir + "/child_" + std::to_string(i) + ext).c_str());
    }
  }
  rmdir(dir.c_str());
}

}  // namespace

int runProbeParent(const ProbeOptions& options, const std::string& self_exe) {
  ProbeOptions o = options;
  std::string dir = o.out_dir;
  if (dir.empty()) {
    char templ[] = "/tmp/flip_probe_XXXXXX";
    dir = mkdtemp(templ) != nullptr ? templ : "/tmp";
  }
  std::signal(SIGINT, [](int) { g_interrupted = true; });
  std::signal(SIGTERM, [](int) { g_interrupted = true; });
  // The machine is shared: record how busy it was before the probe started.
  const auto idle0 = systemTicks();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double background = busyPct(idle0, systemTicks());
  o.t0_ns = wallNowNs();
  o.window_start_ns = o.t0_ns + static_cast<int64_t>(o.warmup_s * 1e9);
  o.window_end_ns = o.window_start_ns + static_cast<int64_t>(o.window_s * 1e9);

  const std::vector<pid_t> pids = spawnAll(o, self_exe, dir);
  const WindowSample w = sampleWindow(o, pids);
  const int crashed = reapAll(o, pids);
  nlohmann::json out = {
      {"label", o.label},
      {"procs", o.procs},
      {"rate_hz", o.rate_hz},
      {"pieces", o.pieces},
      {"batch", o.batch},
      {"batch_gap_s", o.batch_gap_s},
      {"cpu_procs_pct_of_one_core",
       100.0 * w.cpu_ticks / static_cast<double>(sysconf(_SC_CLK_TCK)) / o.window_s},
      {"background_busy_pct", background},
      {"system_busy_pct", busyPct(w.sys0, w.sys1)},
      {"rss_mib_mean", mean(w.rss_kb) / 1024.0},
      {"rss_mib_max",
       w.rss_kb.empty()
           ? 0.0
           : static_cast<double>(*std::max_element(w.rss_kb.begin(), w.rss_kb.end())) / 1024.0},
      {"pss_mib_mean", mean(w.pss_kb) / 1024.0},
      {"threads_mean", mean(w.threads)},
      {"crashed", crashed}};
  out.update(aggregate(o, dir));
  if (o.out_dir.empty()) {
    removeResults(o, dir);
  } else {
    out["results"] = dir;
  }
  std::printf("%s\n", out.dump().c_str());
  return g_interrupted ? 130 : 0;
}

}  // namespace flip::tools
