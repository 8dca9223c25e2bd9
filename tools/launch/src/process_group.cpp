// Process group ownership: anchor, spawn (fork + exec with logs and a parent-death signal), reap,
// signal and the final kill that leaves no descendant.
#include "flip/launch/process_group.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <thread>

namespace flip::launch {
namespace {

// Runs in a forked child before exec: default signal handling and an empty mask, so that the
// launcher's blocked set (it waits with sigtimedwait) does not leak into the children.
void resetSignals() {
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD, SIGPIPE, SIGQUIT}) signal(sig, SIG_DFL);
}

// Dies with the launcher; _exit when the launcher already died between fork and prctl.
void dieWithParent(pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(1);
}

// PIDs whose parent is this process (the launcher), from /proc; zombies excluded.
std::vector<pid_t> ownChildren() {
  std::vector<pid_t> out;
  const pid_t self = getpid();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos || close + 4 >= line.size()) continue;
    char state = line[close + 2];
    const long ppid = std::strtol(line.c_str() + close + 4, nullptr, 10);
    if (ppid == self && state != 'Z') out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

}  // namespace

const char* toString(ProcessState state) {
  switch (state) {
    case ProcessState::kRunning:
      return "running";
    case ProcessState::kExited:
      return "exited";
    case ProcessState::kCrashed:
      return "crashed";
    case ProcessState::kStopped:
      return "stopped";
    case ProcessState::kKilled:
      return "killed";
    case ProcessState::kKilledAsScheduled:
      return "killed_as_scheduled";
  }
  return "unknown";
}

bool isFailure(ProcessState state) {
  return state == ProcessState::kCrashed || state == ProcessState::kKilled;
}

ProcessGroup::~ProcessGroup() {
  if (pgid_ > 0 && !closed_) killAll(5.0);
}

Status ProcessGroup::open() {
  opened_ = std::chrono::steady_clock::now();
  if (prctl(PR_SET_CHILD_SUBREAPER, 1) != 0) {
    return Error{std::string("flip_launch: PR_SET_CHILD_SUBREAPER: ") + std::strerror(errno)};
  }
  const pid_t parent = getpid();
  const pid_t anchor = fork();
  if (anchor < 0) return Error{std::string("flip_launch: fork: ") + std::strerror(errno)};
  if (anchor == 0) {
    setpgid(0, 0);
    dieWithParent(parent);
    const int null_fd = ::open("/dev/null", O_RDWR);
    for (int fd = 0; fd < 3; ++fd) dup2(null_fd, fd);
    close_range(3, ~0U, 0);  // no inherited lock files or pipes
    resetSignals();
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) signal(sig, SIG_IGN);
    for (;;) pause();
  }
  setpgid(anchor, anchor);  // also done by the anchor: whichever runs first wins the race
  pgid_ = anchor;
  anchor_alive_ = true;
  return {};
}

Result<ProcessGroup::Pending> ProcessGroup::forkChild(const ChildSpec& spec) {
  const auto openFile = [](const std::filesystem::path& path, int flags) -> Result<int> {
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
    if (fd < 0) return Error{"flip_launch: " + path.string() + ": " + std::strerror(errno)};
    return fd;
  };
  const int kWrite = O_WRONLY | O_CREAT | O_TRUNC;
  Result<int> log_fd = openFile(spec.log, kWrite);
  if (!log_fd) return log_fd.error();
  Result<int> err_fd =
      spec.stderr_log.empty() ? Result<int>(*log_fd) : openFile(spec.stderr_log, kWrite);
  Result<int> in_fd = spec.stdin_fd >= 0        ? Result<int>(spec.stdin_fd)
                      : spec.stdin_file.empty() ? openFile("/dev/null", O_RDONLY)
                                                : openFile(spec.stdin_file, O_RDONLY);
  const auto closeOwn = [&] {
    if (*log_fd >= 0) ::close(*log_fd);
    if (err_fd && *err_fd != *log_fd) ::close(*err_fd);
    if (in_fd && *in_fd != spec.stdin_fd) ::close(*in_fd);
  };
  if (!err_fd || !in_fd) {
    const Error error = !err_fd ? err_fd.error() : in_fd.error();
    closeOwn();
    return error;
  }
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    closeOwn();
    return Error{std::string("flip_launch: pipe: ") + std::strerror(errno)};
  }
  std::vector<std::string> argv_text{spec.binary.string()};
  argv_text.insert(argv_text.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, pgid_);
    dieWithParent(parent);
    resetSignals();
    dup2(*in_fd, 0);
    dup2(*log_fd, 1);
    dup2(*err_fd, 2);
    if (spec.nice_increment > 0) {
      errno = 0;
      [[maybe_unused]] const int niced = nice(spec.nice_increment);
    }
    if (spec.binary.has_parent_path()) {
      execv(argv[0], argv.data());
    } else {
      execvp(argv[0], argv.data());
    }
    const int error = errno;
    [[maybe_unused]] const ssize_t n = write(report[1], &error, sizeof(error));
    _exit(127);
  }
  closeOwn();
  ::close(report[1]);
  if (pid < 0) {
    ::close(report[0]);
    return Error{std::string("flip_launch: fork: ") + std::strerror(errno)};
  }
  setpgid(pid, pgid_);
  return Pending{spec, pid, report[0]};
}

Result<std::size_t> ProcessGroup::confirm(const Pending& pending) {
  // The pipe closes on a successful exec (O_CLOEXEC); a failed exec writes its errno first.
  int exec_error = 0;
  const ssize_t got = read(pending.report_fd, &exec_error, sizeof(exec_error));
  ::close(pending.report_fd);
  if (got == static_cast<ssize_t>(sizeof(exec_error))) {
    waitpid(pending.pid, nullptr, 0);
    return Error{"flip_launch: cannot start " + pending.spec.binary.string() + ": " +
                 std::strerror(exec_error)};
  }
  ProcessRecord record;
  record.spec = pending.spec;
  record.pid = pending.pid;
  records_.push_back(record);
  return records_.size() - 1;
}

Result<std::size_t> ProcessGroup::spawn(const ChildSpec& spec) {
  auto pending = forkChild(spec);
  if (!pending) return pending.error();
  return confirm(*pending);
}

Status ProcessGroup::spawnAll(const std::vector<ChildSpec>& specs) {
  std::vector<Pending> pending;
  std::optional<Error> first_error;
  for (const ChildSpec& spec : specs) {
    auto forked = forkChild(spec);
    if (!forked) {
      first_error = forked.error();
      break;
    }
    pending.push_back(*forked);
  }
  for (const Pending& p : pending) {
    if (auto confirmed = confirm(p); !confirmed && !first_error) first_error = confirmed.error();
  }
  if (first_error) return *first_error;
  return {};
}

bool ProcessGroup::reapOne(bool& reaped, std::vector<std::size_t>& ended) {
  int status = 0;
  const pid_t pid = waitpid(-1, &status, WNOHANG);
  reaped = pid > 0;
  if (pid < 0) return errno != ECHILD;
  if (pid == 0) return true;
  if (pid == pgid_) anchor_alive_ = false;
  for (std::size_t i = 0; i < records_.size(); ++i) {
    ProcessRecord& r = records_[i];
    if (r.pid != pid || r.state != ProcessState::kRunning) continue;
    r.ended_after_s = elapsed();
    if (WIFEXITED(status)) {
      r.exit_code = WEXITSTATUS(status);
      r.state = r.exit_code == 0 ? ProcessState::kExited : ProcessState::kCrashed;
    } else if (WIFSIGNALED(status)) {
      r.signal = WTERMSIG(status);
      if (r.signal == SIGTERM && r.sent_term) {
        r.state = ProcessState::kStopped;
      } else if (r.signal == SIGKILL && r.scheduled_kill) {
        r.state = ProcessState::kKilledAsScheduled;
      } else if (r.signal == SIGKILL && r.sent_kill) {
        r.state = ProcessState::kKilled;
      } else {
        r.state = ProcessState::kCrashed;
      }
    }
    ended.push_back(i);
  }
  return true;
}

std::vector<std::size_t> ProcessGroup::reap() {
  std::vector<std::size_t> ended;
  bool reaped = true;
  while (reaped && reapOne(reaped, ended)) {
  }
  return ended;
}

void ProcessGroup::terminate(std::size_t index) {
  ProcessRecord& r = records_[index];
  if (r.state != ProcessState::kRunning) return;
  r.sent_term = true;
  kill(r.pid, SIGTERM);
}

void ProcessGroup::killScheduled(std::size_t index) {
  ProcessRecord& r = records_[index];
  if (r.state != ProcessState::kRunning) return;
  r.scheduled_kill = true;
  kill(r.pid, SIGKILL);  // unreaped, so the PID is still this child's
}

void ProcessGroup::terminateAll() {
  if (pgid_ <= 0 || !anchor_alive_) return;
  for (auto& r : records_) {
    if (r.state == ProcessState::kRunning) r.sent_term = true;
  }
  killpg(pgid_, SIGTERM);
}

bool ProcessGroup::killAll(double wait_s) {
  if (pgid_ <= 0) return true;
  for (auto& r : records_) {
    if (r.state == ProcessState::kRunning) r.sent_kill = true;
  }
  if (anchor_alive_) {
    // The anchor is alive (or a zombie) until reaped below: the group id is still ours.
    killpg(pgid_, SIGKILL);
  } else {
    for (const auto& r : records_) {
      if (r.state == ProcessState::kRunning) kill(r.pid, SIGKILL);
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  auto next_scan = std::chrono::steady_clock::now();
  for (;;) {
    std::vector<std::size_t> ended;
    bool reaped = true;
    bool any_left = true;
    while (reaped && (any_left = reapOne(reaped, ended))) {
    }
    if (!any_left) break;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    if (now >= next_scan) {
      // Descendants that escaped the group (setsid) came back to us as orphans: kill them by PID.
      for (pid_t stray : ownChildren()) kill(stray, SIGKILL);
      next_scan = now + std::chrono::milliseconds(100);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  closed_ = true;
  return true;
}

bool ProcessGroup::anyRunning() const {
  for (const auto& r : records_) {
    if (r.state == ProcessState::kRunning) return true;
  }
  return false;
}

double ProcessGroup::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
}

}  // namespace flip::launch
