// flip_launch end to end with stand-in children (fake_process.cpp): a clean run, a crash, the
// timeout, SIGINT and SIGKILL to the launcher, concurrent runs, and bad input. Every test checks
// by PID afterwards that no process of the run (grandchildren included) survived.
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

extern "C" char** environ;

bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z' &&
         line[close + 2] != 'X';
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json readJson(const fs::path& path) {
  return nlohmann::json::parse(slurp(path), nullptr, false);
}

bool waitUntil(const std::function<bool()>& done, double seconds) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = dir_ / "fake.yaml";
    std::ofstream(scenario_) << "name: fake\nduration_s: 5\nagents: {count: 4}\n"
                                "world: {map: {kind: empty}}\n";
  }

  void TearDown() override {
    // Last line of defence: kill what a failed test left behind, by the groups and PIDs it
    // recorded (a group only while its anchor lives, so the id cannot have been reused).
    for (const auto& run : runs_) {
      const auto processes = readJson(run / "processes.json");
      if (processes.is_object() && processes["pgid"].is_number()) {
        const auto pgid = processes["pgid"].get<pid_t>();
        if (alive(pgid)) killpg(pgid, SIGKILL);
      }
    }
    for (pid_t pid : survivors()) kill(pid, SIGKILL);
  }

  // Starts flip_launch with the fake children and `env` added; output goes to <run>.out.
  pid_t start(const std::string& run, std::vector<std::string> args,
              const std::map<std::string, std::string>& env = {}, bool stdout_closed = false,
              int stdin_fd = -1) {
    const fs::path run_dir = dir_ / run;
    runs_.push_back(run_dir);
    std::vector<std::string> argv = {FLIP_LAUNCH_BIN,
                                     "run",
                                     scenario_.string(),
                                     "--out",
                                     run_dir.string(),
                                     "--lock-dir",
                                     (dir_ / "locks").string(),
                                     "--world-bin",
                                     FLIP_FAKE_BIN,
                                     "--recorder-bin",
                                     FLIP_FAKE_BIN,
                                     "--agent-bin",
                                     FLIP_FAKE_BIN,
                                     "--grace",
                                     "1"};
    argv.insert(argv.end(), args.begin(), args.end());
    return spawn(argv, env, dir_ / (run + ".out"), stdout_closed, stdin_fd);
  }

  // `stdout_closed`: stdout is a pipe whose reading end is already closed (`flip run | head`
  // after head exits); stderr still goes to `output`.
  // `stdin_fd` >= 0 becomes its standard input.
  pid_t spawn(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
              const fs::path& output, bool stdout_closed = false, int stdin_fd = -1) {
    std::vector<std::string> env_text;
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::string(*e).rfind("FLIP_FAKE_", 0) != 0) env_text.emplace_back(*e);
    }
    for (const auto& [k, v] : env) env_text.push_back(k + "=" + v);
    std::vector<char*> argv, envp;
    std::vector<std::string> args_copy = args;
    for (auto& a : args_copy) argv.push_back(a.data());
    for (auto& e : env_text) envp.push_back(e.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    int pipe_fds[2] = {-1, -1};
    if (stdout_closed && pipe(pipe_fds) != 0) return -1;
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(stdout_closed ? pipe_fds[1] : fd, 1);
      dup2(fd, 2);
      if (stdin_fd >= 0) dup2(stdin_fd, 0);
      if (stdout_closed) close(pipe_fds[0]);
      execve(argv[0], argv.data(), envp.data());
      _exit(127);
    }
    if (stdout_closed) {
      close(pipe_fds[0]);  // nobody reads: the launcher's first write raises SIGPIPE
      close(pipe_fds[1]);
    }
    return pid;
  }

  // Exit status of the launcher, or -1 (and it is killed) when it takes longer than `seconds`.
  static int finish(pid_t pid, double seconds) {
    int status = 0;
    const bool done = waitUntil([&] { return waitpid(pid, &status, WNOHANG) == pid; }, seconds);
    if (!done) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  // Every PID a run recorded (processes.json, the group anchor, the fakes' own pid files).
  std::set<pid_t> recordedPids() const {
    std::set<pid_t> pids;
    for (const auto& run : runs_) {
      const auto processes = readJson(run / "processes.json");
      if (processes.is_object()) {
        pids.insert(processes["pgid"].get<pid_t>());
        for (const auto& p : processes["processes"]) pids.insert(p["pid"].get<pid_t>());
      }
      std::error_code ec;
      for (const auto& f : fs::directory_iterator(run / "pids", ec)) {
        const std::string text = f.path().extension() == ".pid" ? slurp(f.path()) : "";
        if (!text.empty()) pids.insert(std::stoi(text));
      }
    }
    return pids;
  }

  std::vector<pid_t> survivors() const {
    std::vector<pid_t> out;
    for (pid_t pid : recordedPids()) {
      if (pid > 0 && alive(pid)) out.push_back(pid);
    }
    return out;
  }

  // Waits briefly for reparented zombies to be reaped by init, then lists the live ones.
  std::vector<pid_t> settledSurvivors() const {
    waitUntil([this] { return survivors().empty(); }, 2.0);
    return survivors();
  }

  // True once the world is ready, the launcher has recorded its processes and `pid_files` stand-ins
  // (and grandchildren) have written their pid files.
  bool waitUntilFlying(const std::string& run, std::size_t pid_files) const {
    const fs::path dir = dir_ / run;
    return waitUntil(
        [&] {
          std::error_code ec;
          std::size_t files = 0;
          for (const auto& f : fs::directory_iterator(dir / "pids", ec)) {
            files += f.path().extension() == ".pid" ? 1 : 0;
          }
          const auto processes = readJson(dir / "processes.json");
          return fs::exists(dir / "ready.json") && files == pid_files && processes.is_object() &&
                 processes["processes"].size() == 6;
        },
        10.0);
  }

  std::string output(const std::string& run) const { return slurp(dir_ / (run + ".out")); }

  std::map<std::string, nlohmann::json> processesByName(const std::string& run) const {
    std::map<std::string, nlohmann::json> out;
    const auto processes = readJson(dir_ / run / "processes.json");
    if (!processes.is_object()) return out;
    for (const auto& p : processes["processes"]) {
      out[p["name"].get<std::string>()] = p;
    }
    return out;
  }

  flip_test::TempDir temp_{"supervisor"};
  const fs::path dir_ = temp_.path();
  fs::path scenario_;
  std::vector<fs::path> runs_;
};

TEST_F(SupervisorTest, CompletesARunAndLeavesNoSurvivors) {
  const int code = finish(start("ok", {"--agents", "3"}), 20.0);
  EXPECT_EQ(code, 0) << output("ok");
  const auto procs = processesByName("ok");
  ASSERT_EQ(procs.size(), 5u);
  EXPECT_EQ(procs.at("world")["state"], "exited");
  for (const auto& [name, p] : procs) {
    EXPECT_EQ(p["exit_code"], 0) << name;
    EXPECT_TRUE(fs::exists(dir_ / "ok" / "logs" / (name + ".log"))) << name;
  }
  EXPECT_TRUE(procs.count("agent_002") == 1 && procs.count("agent_003") == 0);
  EXPECT_EQ(readJson(dir_ / "ok" / "processes.json")["outcome"], "completed");
  EXPECT_EQ(readJson(dir_ / "ok" / "summary.json")["processes_crashed"], 0);
  const std::string out = output("ok");
  EXPECT_NE(out.find("ready after"), std::string::npos) << out;
  EXPECT_NE(out.find("agents_reached_goal"), std::string::npos) << out;
  EXPECT_NE(slurp(dir_ / "ok" / "scenario.yaml").find("count: 3"), std::string::npos);
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, APartOfARunAcrossHostsStartsItsAgentsOnlyAndStopsWhenItsInputEnds) {
  int input[2];
  ASSERT_EQ(pipe2(input, O_CLOEXEC), 0);
  // 4 agents on 2 hosts: part 2 flies agents 2 and 3, without the world and the recorder.
  const pid_t launcher = start(
      "part2", {"--part", "2/2", "--peers", "127.0.0.1,10.0.0.2", "--domain", "7", "--stop-on-eof"},
      {}, false, input[0]);
  close(input[0]);
  const bool up = waitUntil(
      [&] {
        const auto procs = processesByName("part2");
        return procs.size() == 2 && procs.count("agent_002") == 1 && procs.count("agent_003") == 1;
      },
      10.0);
  EXPECT_TRUE(up) << output("part2");
  EXPECT_NE(slurp(dir_ / "part2" / "scenario.yaml").find("10.0.0.2"), std::string::npos);
  close(input[1]);  // what flip_launch run --hosts does to stop a part
  EXPECT_EQ(finish(launcher, 20.0), 128 + SIGHUP) << output("part2");
  for (const auto& [name, p] : processesByName("part2")) {
    EXPECT_EQ(p["exit_code"], 0) << name;  // stopped by the launcher's SIGTERM
  }
  EXPECT_NE(output("part2").find("standard input ended"), std::string::npos) << output("part2");
  EXPECT_FALSE(fs::exists(dir_ / "part2" / "summary.json"));
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, KillsRestartsAndStartsAgentsOnTheScenarioSchedule) {
  // Sim time is the fake recorder's (its wall seconds since it started).
  std::ofstream(dir_ / "process_faults.yaml")
      << "name: process_faults\nduration_s: 5\nagents: {count: 4}\n"
         "world: {map: {kind: empty}}\n"
         "faults:\n"
         "  - {agent: 1, type: kill, at_s: 0.4, until_s: 0.9}\n"
         "  - {agent: 2, type: late_join, at_s: 0.6}\n"
         "  - {agent: 3, type: kill, at_s: 0.7}\n";
  scenario_ = dir_ / "process_faults.yaml";
  const int code = finish(start("sched", {}, {{"FLIP_FAKE_WORLD_RUN_S", "2.5"}}), 20.0);
  EXPECT_EQ(code, 0) << output("sched");
  const auto procs = processesByName("sched");
  ASSERT_EQ(procs.size(), 7u) << output("sched");  // world, recorder, 4 agents, 1 restart
  EXPECT_EQ(procs.at("agent_001")["state"], "killed_as_scheduled");
  EXPECT_EQ(procs.at("agent_001")["signal"], SIGKILL);
  EXPECT_EQ(procs.at("agent_001.2")["state"], "exited");
  EXPECT_EQ(procs.at("agent_003")["state"], "killed_as_scheduled");
  EXPECT_EQ(procs.at("agent_002")["state"], "exited");
  EXPECT_EQ(procs.at("agent_000")["state"], "exited");
  // The restart says --rejoin; the late joiner does not (its body waits at its start).
  EXPECT_NE(slurp(dir_ / "sched" / "logs" / "agent_001.2.log").find("rejoin"), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "sched" / "logs" / "agent_002.log").find("rejoin"), std::string::npos);
  // Killed after at_s, restarted after until_s: the order the launcher reported them in.
  const std::string out = output("sched");
  const auto kill1 = out.find("killed agent_001 (scheduled at 0.4 s)");
  const auto join2 = out.find("started agent_002 (late join at 0.6 s)");
  const auto kill3 = out.find("killed agent_003 (scheduled at 0.7 s)");
  const auto restart1 = out.find("started agent_001.2 (restart at 0.9 s)");
  ASSERT_NE(kill1, std::string::npos) << out;
  ASSERT_NE(join2, std::string::npos) << out;
  ASSERT_NE(kill3, std::string::npos) << out;
  ASSERT_NE(restart1, std::string::npos) << out;
  EXPECT_TRUE(kill1 < join2 && join2 < kill3 && kill3 < restart1) << out;
  const auto summary = readJson(dir_ / "sched" / "summary.json");
  EXPECT_EQ(summary["processes_crashed"], 0);
  EXPECT_EQ(summary["processes_killed_as_scheduled"], 2);
  EXPECT_EQ(summary["processes_started_in_flight"], 2);
  EXPECT_EQ(readJson(dir_ / "sched" / "processes.json")["outcome"], "completed");
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, KillsTheRecorderAndStartsItAgainWithResume) {
  std::ofstream(dir_ / "recorder_kill.yaml")
      << "name: recorder_kill\nduration_s: 5\nagents: {count: 3}\n"
         "world: {map: {kind: empty}}\n"
         "faults:\n"
         "  - {process: recorder, type: kill, at_s: 0.4, until_s: 3.0}\n";
  scenario_ = dir_ / "recorder_kill.yaml";
  const int code = finish(start("rec", {}, {{"FLIP_FAKE_WORLD_RUN_S", "4"}}), 20.0);
  EXPECT_EQ(code, 0) << output("rec");
  const auto procs = processesByName("rec");
  ASSERT_EQ(procs.size(), 6u) << output("rec");  // world, 2 recorders, 3 agents
  EXPECT_EQ(procs.at("recorder")["state"], "killed_as_scheduled");
  EXPECT_EQ(procs.at("recorder.2")["state"], "exited");
  EXPECT_EQ(procs.at("recorder.2")["exit_code"], 0);
  EXPECT_NE(slurp(dir_ / "rec" / "logs" / "recorder.2.log").find("resume"), std::string::npos);
  // The restart waits for the sim time of until_s although progress.json stood still meanwhile
  // (more than the 2 s the launcher's clock extrapolates a silent recorder).
  const std::string out = output("rec");
  const auto kill = out.find("killed the recorder (scheduled at 0.4 s)");
  const auto restart = out.find("started recorder.2 (restart at 3.0 s");
  ASSERT_NE(kill, std::string::npos) << out;
  ASSERT_NE(restart, std::string::npos) << out;
  EXPECT_LT(kill, restart);
  const auto summary = readJson(dir_ / "rec" / "summary.json");  // the second recorder's
  EXPECT_EQ(summary["processes_killed_as_scheduled"], 1);
  EXPECT_EQ(summary["processes_started_in_flight"], 1);
  EXPECT_EQ(readJson(dir_ / "rec" / "processes.json")["outcome"], "completed");
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, KillsTheWorldAndStartsItAgainWithResumeAndTheRunEndsWithIt) {
  std::ofstream(dir_ / "world_kill.yaml")
      << "name: world_kill\nduration_s: 5\nagents: {count: 2}\n"
         "world: {map: {kind: empty}}\n"
         "faults:\n"
         "  - {process: world, type: kill, at_s: 0.3, until_s: 2.8}\n";
  scenario_ = dir_ / "world_kill.yaml";
  const int code = finish(start("wk", {}, {{"FLIP_FAKE_WORLD_RUN_S", "1.0"}}), 20.0);
  EXPECT_EQ(code, 0) << output("wk");
  const auto procs = processesByName("wk");
  ASSERT_EQ(procs.size(), 5u) << output("wk");  // 2 worlds, recorder, 2 agents
  EXPECT_EQ(procs.at("world")["state"], "killed_as_scheduled");
  EXPECT_EQ(procs.at("world.2")["state"], "exited");
  EXPECT_NE(slurp(dir_ / "wk" / "logs" / "world.2.log").find("resume"), std::string::npos);
  const std::string out = output("wk");
  EXPECT_NE(out.find("killed the world (scheduled at 0.3 s)"), std::string::npos) << out;
  EXPECT_NE(out.find("started world.2 (restart at 2.8 s, from its checkpoint)"), std::string::npos)
      << out;
  // The second world's end is the run's end: agents, then the recorder, stopped in order.
  EXPECT_NE(out.find("the world finished the flight"), std::string::npos) << out;
  EXPECT_EQ(procs.at("recorder")["state"], "exited");
  EXPECT_EQ(readJson(dir_ / "wk" / "processes.json")["outcome"], "completed");
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, AClosedStdoutDoesNotKillTheLauncherBeforeItsTeardown) {
  const int code = finish(start("pipe", {"--agents", "3"}, {}, /*stdout_closed=*/true), 20.0);
  EXPECT_EQ(code, 0) << "exit " << code << " (141 = SIGPIPE)\n" << output("pipe");
  EXPECT_EQ(readJson(dir_ / "pipe" / "processes.json")["outcome"], "completed");
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, ReportsACrashedAgentAndExitsNonZero) {
  const int code = finish(start("crash", {}, {{"FLIP_FAKE_CRASH", "agent_001"}}), 20.0);
  EXPECT_EQ(code, 1) << output("crash");
  const auto procs = processesByName("crash");
  EXPECT_EQ(procs.at("agent_001")["state"], "crashed");
  EXPECT_EQ(procs.at("agent_001")["signal"], SIGABRT);
  EXPECT_EQ(procs.at("agent_000")["state"], "exited");
  EXPECT_EQ(readJson(dir_ / "crash" / "summary.json")["processes_crashed"], 1);
  EXPECT_NE(output("crash").find("agent_001 crashed: killed by signal 6 (SIGABRT)"),
            std::string::npos)
      << output("crash");
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, FailsTheRunWhenTheWorldCrashesBeforeReady) {
  const auto start_time = Clock::now();
  const int code = finish(start("world", {},
                                {{"FLIP_FAKE_CRASH", "world"},
                                 {"FLIP_FAKE_CRASH_HOW", "exit"},
                                 {"FLIP_FAKE_CRASH_AFTER_S", "0"},
                                 {"FLIP_FAKE_READY_DELAY_S", "5"}}),
                          20.0);
  EXPECT_EQ(code, 1) << output("world");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start_time).count(), 4.0);
  EXPECT_EQ(processesByName("world").at("world")["exit_code"], 3);
  EXPECT_NE(output("world").find("world crashed: exit code 3"), std::string::npos);
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, EnforcesTheTimeoutEvenWhenChildrenIgnoreSigterm) {
  const auto start_time = Clock::now();
  const int code = finish(start("timeout", {"--timeout", "1", "--grace", "0.5"},
                                {{"FLIP_FAKE_IGNORE_TERM", "*"}, {"FLIP_FAKE_WORLD_RUN_S", "60"}}),
                          20.0);
  const double took = std::chrono::duration<double>(Clock::now() - start_time).count();
  EXPECT_EQ(code, 3) << output("timeout");
  EXPECT_GT(took, 1.0);
  EXPECT_LT(took, 8.0);  // 1 s timeout + 0.5 s grace + the kill, with slack for a loaded machine
  for (const auto& [name, p] : processesByName("timeout")) EXPECT_EQ(p["state"], "killed") << name;
  EXPECT_NE(output("timeout").find("wall timeout of 1 s reached"), std::string::npos);
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, KillsAndReportsAnAgentThatDoesNotStop) {
  const int code =
      finish(start("hung", {"--grace", "0.5"}, {{"FLIP_FAKE_IGNORE_TERM", "agent_002"}}), 20.0);
  EXPECT_EQ(code, 1) << output("hung");
  EXPECT_EQ(processesByName("hung").at("agent_002")["state"], "killed");
  EXPECT_EQ(processesByName("hung").at("agent_001")["state"], "exited");
  EXPECT_NE(output("hung").find("agent_002 did not stop within the grace period"),
            std::string::npos);
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, SigintToTheLauncherTearsDownTheWholeGroup) {
  const pid_t launcher =
      start("sigint", {}, {{"FLIP_FAKE_GRANDCHILD", "1"}, {"FLIP_FAKE_WORLD_RUN_S", "60"}});
  const fs::path run = dir_ / "sigint";
  ASSERT_TRUE(waitUntilFlying("sigint", 10));
  const auto before = survivors();
  EXPECT_EQ(before.size(), 1u + 6u + 4u) << "anchor, 6 fakes, 4 grandchildren";
  kill(launcher, SIGINT);
  EXPECT_EQ(finish(launcher, 10.0), 128 + SIGINT) << output("sigint");
  EXPECT_EQ(readJson(run / "processes.json")["outcome"], "interrupted");
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, ChildrenDieWhenTheLauncherIsKilled) {
  const pid_t launcher = start("sigkill", {}, {{"FLIP_FAKE_WORLD_RUN_S", "60"}});
  ASSERT_TRUE(waitUntilFlying("sigkill", 6));
  ASSERT_EQ(survivors().size(), 7u);
  kill(launcher, SIGKILL);
  finish(launcher, 5.0);
  EXPECT_TRUE(settledSurvivors().empty()) << "PR_SET_PDEATHSIG should have killed every child";
}

TEST_F(SupervisorTest, ConcurrentRunsGetDifferentDomains) {
  const pid_t a = start("a", {});
  const pid_t b = start("b", {});
  EXPECT_EQ(finish(a, 20.0), 0) << output("a");
  EXPECT_EQ(finish(b, 20.0), 0) << output("b");
  const int domain_a = readJson(dir_ / "a" / "processes.json")["domain_id"];
  const int domain_b = readJson(dir_ / "b" / "processes.json")["domain_id"];
  EXPECT_NE(domain_a, domain_b);
  EXPECT_NE(slurp(dir_ / "a" / "logs" / "agent_000.log").find("domain " + std::to_string(domain_a)),
            std::string::npos);
  EXPECT_TRUE(settledSurvivors().empty());
}

TEST_F(SupervisorTest, CheckListsEveryProblemWithExitCode2) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "agents: {count: -3, radius: 1}\nrecorder: {rate_hz: 0}\n";
  const pid_t pid =
      spawn({FLIP_LAUNCH_BIN, "check", bad.string(), "--set", "seed=x"}, {}, dir_ / "check.out");
  EXPECT_EQ(finish(pid, 10.0), 2);
  const std::string out = slurp(dir_ / "check.out");
  EXPECT_NE(out.find(bad.string() + ": agents.count: expected an integer in [1, 1000], got -3"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(bad.string() + ": agents.radius: unknown key (did you mean 'radius_m'?)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(bad.string() + ": recorder.rate_hz: expected a number in (0, 1000], got 0"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--set seed=x: seed: expected an integer in [0, 2^64), got 'x'"),
            std::string::npos)
      << out;
}

TEST_F(SupervisorTest, CheckAndRunRefuseAgentsPlacedBelowTheGround) {
  const fs::path low = dir_ / "low.yaml";
  std::ofstream(low) << "agents: {count: 8, start_center: [0, 0, 0.5]}\n"
                        "world: {map: {kind: empty}}\n";
  EXPECT_EQ(finish(spawn({FLIP_LAUNCH_BIN, "check", low.string()}, {}, dir_ / "low.out"), 10.0), 2);
  const std::string out = slurp(dir_ / "low.out");
  EXPECT_NE(out.find(low.string() + ": agents.start_center: agent 0 at (-0.90, -0.90, -0.40): "
                                    "below the ground (z < radius 0.15 m)"),
            std::string::npos)
      << out;
  scenario_ = low;
  EXPECT_EQ(finish(start("low", {}), 10.0), 2);  // nothing is started
  EXPECT_FALSE(fs::exists(dir_ / "low" / "processes.json"));
}

TEST_F(SupervisorTest, RefusesToStartWithoutItsBinaries) {
  const int code = finish(start("nobin", {"--agent-bin", (dir_ / "missing").string()}), 10.0);
  EXPECT_EQ(code, 1);
  EXPECT_NE(output("nobin").find("missing is missing or not executable"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "nobin"));
}

}  // namespace
