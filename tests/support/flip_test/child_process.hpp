// A process a test starts: in its own process group (so it and what it starts can be ended by
// id), output to a log file or inherited, killed with the test (PR_SET_PDEATHSIG). Ended only by
// its pid and group id: SIGTERM, a grace period, then SIGKILL to its group. Never by name.
#pragma once

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace flip::testing {

struct ExitStatus {
  int code = -1;   // the exit code, or -1 when a signal ended it
  int signal = 0;  // the signal that ended it, or 0
  bool success() const { return signal == 0 && code == 0; }
  std::string describe() const {
    return signal != 0 ? "killed by signal " + std::to_string(signal)
                       : "exit code " + std::to_string(code);
  }
};

class ChildProcess {
 public:
  // argv[0] is the executable's path. An empty `log` keeps the test's stdout and stderr. A
  // program that cannot be executed exits with code 127.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log = {},
                        std::chrono::milliseconds grace = std::chrono::seconds(10))
      : grace_(grace) {
    std::vector<char*> args;
    for (const std::string& a : argv) {
      args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    const std::string log_path = log.string();
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (!log_path.empty()) {
        const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) {
          _exit(126);
        }
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
        close(fd);
      }
      execv(args[0], args.data());
      _exit(127);
    }
    if (pid_ > 0) {
      setpgid(pid_, pid_);  // also from here, so the group exists before the constructor returns
    }
  }

  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Still running: SIGTERM, `grace`, then SIGKILL to its group; always reaped.
  ~ChildProcess() {
    if (pid_ <= 0 || status_) {
      return;
    }
    ::kill(pid_, SIGTERM);
    if (!waitExit(grace_)) {
      kill();
    }
  }

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

  // How it ended, once it ends within `timeout` (then reaped); nullopt while it runs.
  std::optional<ExitStatus> waitExit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() >= deadline) {
        return std::nullopt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status_;
  }

  // False once it ended (reaps it without blocking).
  bool running() {
    if (pid_ <= 0 || status_) {
      return false;
    }
    int raw = 0;
    const pid_t r = waitpid(pid_, &raw, WNOHANG);
    if (r == pid_) {
      ExitStatus s;
      if (WIFEXITED(raw)) {
        s.code = WEXITSTATUS(raw);
      } else if (WIFSIGNALED(raw)) {
        s.signal = WTERMSIG(raw);
      }
      status_ = s;
    } else if (r < 0 && errno == ECHILD) {
      status_ = ExitStatus{};  // reaped elsewhere: nothing left to end
    }
    return !status_;
  }

  // SIGTERM to this pid, then waitExit.
  std::optional<ExitStatus> terminate(std::chrono::milliseconds timeout) {
    if (!running()) {
      return status_;
    }
    ::kill(pid_, SIGTERM);
    return waitExit(timeout);
  }

  // SIGKILL to its whole group, then reaps it.
  void kill() {
    if (!running()) {
      return;
    }
    ::kill(-pid_, SIGKILL);
    waitExit(std::chrono::seconds(5));
  }

 private:
  pid_t pid_ = -1;
  std::chrono::milliseconds grace_;
  std::optional<ExitStatus> status_;
};

}  // namespace flip::testing
