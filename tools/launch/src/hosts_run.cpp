// A run across hosts: stage the scenario on every host, start each part's launcher there, relay
// their output, stop them all on a failure or a signal, then fetch and merge their run directories.
#include "flip/launch/hosts_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>

#include "flip/common/own_executable.hpp"
#include "flip/launch/blocked_signals.hpp"
#include "flip/launch/domain_lease.hpp"
#include "flip/launch/launcher.hpp"
#include "flip/launch/process_group.hpp"
#include "flip/launch/run_files.hpp"
#include "flip/protocol/host_layout.hpp"

namespace flip::launch {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kExitFailed = 1;
constexpr int kExitInvalid = 2;
constexpr double kStageTimeoutS = 120.0;  // copying the scenario to a host, fetching a part
// After the first part ended, the others' agents leave by themselves (PartExit: when the
// recorder has gone, at most 30 s after the stop); then their standard input is closed.
constexpr double kOtherPartsLingerS = 45.0;

// This flip_launch, for hosts that do not name theirs (or the name, found in PATH there).
std::string launcherPath() {
  const std::filesystem::path self = ownExecutable();
  return self.empty() ? "flip_launch" : self.string();
}

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One part's files on its host and here.
struct Part {
  int number = 1;  // 1-based
  HostEntry host;
  std::string remote_dir;     // its run directory on its host
  std::string staged;         // the scenario copy on its host
  std::filesystem::path log;  // its launcher's output, here
  std::size_t record = 0;     // in the process group
  int stdin_write = -1;       // closing it stops the part
  std::streamoff shown = 0;   // bytes of `log` already relayed
  std::string partial;        // an unfinished last line of `log`
  bool ended = false;
  int exit_code = -1;
};

// Runs one short command (staging, fetching, cleaning) to its end or `timeout_s`.
Status runToEnd(const ChildSpec& spec, double timeout_s) {
  ProcessGroup group;
  if (Status opened = group.open(); !opened) return opened;
  Result<std::size_t> spawned = group.spawn(spec);
  if (!spawned) return spawned.error();
  const auto start = Clock::now();
  while (group.running(*spawned) && since(start) < timeout_s) {
    group.reap();
    if (group.running(*spawned)) usleep(20000);
  }
  const bool finished = !group.running(*spawned);
  group.killAll(2.0);
  const ProcessRecord& r = group.records()[*spawned];
  if (!finished) return Error{spec.name + " did not finish within " + std::to_string(timeout_s)};
  if (r.state != ProcessState::kExited) {
    return Error{describeEnd(r) + " (its output: " + spec.log.string() + ")"};
  }
  return Status::success();
}

ChildSpec specOn(const HostEntry& host, const std::string& name, const std::string& command,
                 const std::filesystem::path& log) {
  const std::vector<std::string> argv = commandOn(host, command);
  ChildSpec spec;
  spec.name = name;
  spec.binary = argv.front();
  spec.args.assign(argv.begin() + 1, argv.end());
  spec.log = log;
  return spec;
}

class HostsRun {
 public:
  HostsRun(const LaunchOptions& o, const HostsFile& hosts, const scenario::Scenario& s,
           std::ostream& out)
      : o_(o), file_(hosts), s_(s), out_(out) {}

  int execute(std::ostream& err);

 private:
  void say(const std::string& line) { out_ << line << "\n" << std::flush; }
  std::string launchCommand(const Part& part) const;
  Status stage(const Part& part);
  Status start();
  void relay(Part& part);
  void stopParts(const std::string& why);  // closes every running part's standard input
  void supervise();
  Status fetch(Part& part);
  void merge();

  const LaunchOptions& o_;
  const HostsFile& file_;
  const scenario::Scenario& s_;
  std::ostream& out_;
  BlockedSignals signals_;
  ProcessGroup group_;
  RunPaths paths_;
  int domain_ = 0;
  std::vector<Part> parts_;
  int signal_ = 0;
  bool timed_out_ = false;
  bool stopping_ = false;
};

std::string HostsRun::launchCommand(const Part& part) const {
  const HostEntry& h = part.host;
  std::string peers;
  for (const HostEntry& other : file_.hosts) peers += (peers.empty() ? "" : ",") + other.address;
  std::vector<std::string> words{h.launcher.empty() ? launcherPath() : h.launcher,
                                 "run",
                                 part.staged,
                                 "--part",
                                 std::to_string(part.number) + "/" + std::to_string(parts_.size()),
                                 "--peers",
                                 peers,
                                 "--domain",
                                 std::to_string(domain_),
                                 "--out",
                                 part.remote_dir,
                                 "--grace",
                                 std::to_string(o_.grace_s),
                                 "--stop-on-eof",
                                 "--agent-nice",
                                 std::to_string(o_.agent_nice),
                                 "--quiet"};
  if (o_.timeout_s) words.insert(words.end(), {"--timeout", std::to_string(*o_.timeout_s)});
  if (!h.lock_dir.empty()) words.insert(words.end(), {"--lock-dir", h.lock_dir});
  std::string command = "exec";
  for (const std::string& w : words) command += " " + shellQuoted(w);
  return command;
}

Status HostsRun::stage(const Part& part) {
  const std::string command =
      "mkdir -p " + shellQuoted(part.host.run_root) + " && cat > " + shellQuoted(part.staged);
  ChildSpec spec =
      specOn(part.host, "staging on host " + std::to_string(part.number), command,
             paths_.dir / "parts" / ("part-" + std::to_string(part.number) + ".stage.log"));
  spec.stdin_file = paths_.scenario();
  return runToEnd(spec, kStageTimeoutS);
}

Status HostsRun::start() {
  for (Part& part : parts_) {
    int pipe_fds[2];
    if (pipe2(pipe_fds, O_CLOEXEC) != 0) return Error{"flip_launch: pipe failed"};
    ChildSpec spec =
        specOn(part.host, "part " + std::to_string(part.number), launchCommand(part), part.log);
    spec.stdin_fd = pipe_fds[0];
    Result<std::size_t> spawned = group_.spawn(spec);
    ::close(pipe_fds[0]);
    if (!spawned) {
      ::close(pipe_fds[1]);
      return spawned.error();
    }
    part.record = *spawned;
    part.stdin_write = pipe_fds[1];
  }
  return Status::success();
}

// Prints the part's new complete output lines, prefixed with its number.
void HostsRun::relay(Part& part) {
  std::ifstream in(part.log, std::ios::binary);
  if (!in) return;
  in.seekg(part.shown);
  std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  part.shown += static_cast<std::streamoff>(chunk.size());
  part.partial += chunk;
  std::size_t line_end = 0;
  while ((line_end = part.partial.find('\n')) != std::string::npos) {
    std::string line = part.partial.substr(0, line_end);
    if (const auto cr = line.rfind('\r'); cr != std::string::npos) line = line.substr(cr + 1);
    out_ << "[" << part.number << "/" << parts_.size() << " " << part.host.address << "] " << line
         << "\n";
    part.partial.erase(0, line_end + 1);
  }
  out_ << std::flush;
}

void HostsRun::stopParts(const std::string& why) {
  if (!stopping_) say("flip_launch: " + why + ": stopping every part");
  stopping_ = true;
  for (Part& part : parts_) {
    if (part.stdin_write >= 0) {
      ::close(part.stdin_write);
      part.stdin_write = -1;
    }
  }
}

void HostsRun::supervise() {
  const double timeout_s = o_.timeout_s.value_or(s_.timeout_s) + 60.0;  // the parts time out first
  const auto start = Clock::now();
  std::optional<double> first_ended_at;
  std::optional<double> stopped_at;
  bool terminated = false;
  for (;;) {
    const int sig = signals_.wait(0.1);
    if (isStopSignal(sig)) {
      if (signal_ == 0) signal_ = sig;
      stopParts("got SIG" + std::string(sigabbrev_np(sig)));
    }
    group_.reap();
    bool any_running = false;
    for (Part& part : parts_) {
      relay(part);
      const ProcessRecord& r = group_.records()[part.record];
      if (!part.ended && r.state != ProcessState::kRunning) {
        part.ended = true;
        part.exit_code = r.state == ProcessState::kExited ? 0 : (r.exit_code > 0 ? r.exit_code : 1);
        if (part.number == 1) first_ended_at = since(start);
        if (part.exit_code != 0 && !stopping_) {
          stopParts("part " + std::to_string(part.number) + " on " + part.host.address +
                    " ended with exit status " + std::to_string(part.exit_code));
        }
      }
      any_running = any_running || !part.ended;
    }
    if (!any_running) break;
    if (first_ended_at && !stopping_ && since(start) - *first_ended_at > kOtherPartsLingerS) {
      stopParts("the flight is over but some parts are still running");
    }
    if (!stopping_ && since(start) > timeout_s) {
      timed_out_ = true;
      stopParts("wall timeout reached");
    }
    if (stopping_ && !stopped_at) stopped_at = since(start);
    if (stopped_at && !terminated && since(start) - *stopped_at > 2 * o_.grace_s + 10.0) {
      say("flip_launch: parts did not stop after their input closed: terminating them");
      group_.terminateAll();
      terminated = true;
    }
  }
  group_.killAll(5.0);
  for (Part& part : parts_) relay(part);
}

// The part's run directory from its host into parts/part-K, then removed there.
Status HostsRun::fetch(Part& part) {
  const std::string name = "part-" + std::to_string(part.number);
  const std::filesystem::path parts = paths_.dir / "parts";
  const std::filesystem::path tar = parts / (name + ".tar");
  ChildSpec pack = specOn(part.host, "fetching " + name,
                          "tar -C " + shellQuoted(part.remote_dir) + " -cf - .", tar);
  pack.stderr_log = parts / (name + ".fetch.log");
  if (Status packed = runToEnd(pack, kStageTimeoutS); !packed) return packed;
  std::filesystem::create_directories(parts / name);
  ChildSpec unpack;
  unpack.name = "unpacking " + name;
  unpack.binary = "tar";
  unpack.args = {"-xf", tar.string(), "-C", (parts / name).string()};
  unpack.log = parts / (name + ".fetch.log");
  if (Status unpacked = runToEnd(unpack, kStageTimeoutS); !unpacked) return unpacked;
  std::filesystem::remove(tar);
  std::filesystem::remove(pack.stderr_log);
  const std::string clean =
      "rm -rf -- " + shellQuoted(part.remote_dir) + " " + shellQuoted(part.staged);
  return runToEnd(specOn(part.host, "cleaning " + name, clean, parts / (name + ".clean.log")),
                  kStageTimeoutS);
}

// Part 1's files become the run's; every part's logs go to logs/; processes.json lists every
// part's processes; summary.json counts their failures.
void HostsRun::merge() {
  namespace fs = std::filesystem;
  const fs::path parts_dir = paths_.dir / "parts";
  nlohmann::json processes = nlohmann::json::array();
  nlohmann::json parts_json = nlohmann::json::array();
  int other_failures = 0;
  fs::create_directories(paths_.logs());
  for (const Part& part : parts_) {
    const fs::path dir = parts_dir / ("part-" + std::to_string(part.number));
    parts_json.push_back({{"part", part.number},
                          {"host", part.host.address},
                          {"exit_code", part.exit_code},
                          {"log", part.log.string()}});
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    if (const auto listed = readJson(dir / "processes.json")) {
      for (nlohmann::json p : listed->value("processes", nlohmann::json::array())) {
        const std::string state = p.value("state", "");
        if (part.number != 1 && (state == "crashed" || state == "killed")) ++other_failures;
        p["part"] = part.number;
        p["log"] = (paths_.logs() / fs::path(p.value("log", "")).filename()).string();
        processes.push_back(p);
      }
    }
    for (const auto& entry : fs::directory_iterator(dir / "logs", ec)) {
      fs::rename(entry.path(), paths_.logs() / entry.path().filename(), ec);
    }
    if (part.number == 1) {
      for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name == "logs" || name == "processes.json" || name == "scenario.yaml") continue;
        fs::rename(entry.path(), paths_.dir / name, ec);
      }
    }
    fs::remove_all(dir, ec);
  }
  nlohmann::json all{{"scenario", s_.name},
                     {"domain_id", domain_},
                     {"launcher_pid", getpid()},
                     {"hosts", parts_json},
                     {"processes", processes}};
  (void)writeFileAtomically(paths_.processes(), all.dump(2) + "\n");
  if (auto summary = readJson(paths_.summary()); summary && summary->is_object()) {
    (*summary)["processes_crashed"] = summary->value("processes_crashed", 0) + other_failures;
    nlohmann::json hosts = nlohmann::json::array();
    for (const Part& part : parts_) hosts.push_back(part.host.address);
    (*summary)["hosts"] = hosts;
    (void)writeFileAtomically(paths_.summary(), summary->dump(2) + "\n");
  }
}

int HostsRun::execute(std::ostream& err) {
  // The domain: given, or the first this host has free (each part locks it on its host).
  const protocol::HostLayout layout(protocol::RunLayout{static_cast<uint32_t>(s_.agents.count)},
                                    s_.network.hosts);
  if (o_.domain || file_.domain) {
    domain_ = o_.domain ? *o_.domain : *file_.domain;
  } else {
    DomainLeaseParams lease_params;
    lease_params.lock_dir = o_.lock_dir;
    lease_params.participants = static_cast<int>(layout.slotsOf(0));
    auto lease = DomainLease::acquire(lease_params);
    if (!lease) {
      err << lease.error().message << "\n";
      return kExitFailed;
    }
    domain_ = lease->domain();
  }
  auto paths = createRunDir(o_.out, s_.name, std::time(nullptr));
  if (!paths) {
    err << paths.error().message << "\n";
    return kExitFailed;
  }
  paths_ = *paths;
  std::filesystem::create_directories(paths_.dir / "parts");
  if (Status written = writeFileAtomically(paths_.scenario(), scenario::toYaml(s_)); !written) {
    err << written.error().message << "\n";
    return kExitFailed;
  }
  const std::string tag = paths_.dir.filename().string() + "-" + std::to_string(getpid());
  for (std::size_t k = 0; k < file_.hosts.size(); ++k) {
    Part part;
    part.number = static_cast<int>(k) + 1;
    part.host = file_.hosts[k];
    const std::string base =
        part.host.run_root + "/flip-" + tag + "-part" + std::to_string(part.number);
    part.remote_dir = base;
    part.staged = base + ".yaml";
    part.log = paths_.dir / "parts" / ("part-" + std::to_string(part.number) + ".log");
    parts_.push_back(part);
  }
  say("flip run " + s_.name + ": " + std::to_string(s_.agents.count) + " agents on " +
      std::to_string(parts_.size()) + " hosts, DDS domain " + std::to_string(domain_) +
      ", run directory " + paths_.dir.string());
  for (const Part& part : parts_) {
    const auto k = static_cast<uint32_t>(part.number - 1);
    say("  part " + std::to_string(part.number) + " on " + part.host.address + " (" +
        (part.host.local()       ? "here"
         : part.host.ssh.empty() ? "exec"
                                 : "ssh " + part.host.ssh) +
        "): agents " + std::to_string(layout.firstAgent(k)) + ".." +
        std::to_string(layout.firstAgent(k) + layout.agentsOf(k) - 1) +
        (k == 0 ? ", the world and the recorder" : ""));
    if (Status staged = stage(part); !staged) {
      err << "flip_launch: cannot copy the scenario to host " << part.number << " ("
          << part.host.address << "): " << staged.error().message << "\n";
      return kExitFailed;
    }
  }
  if (Status opened = group_.open(); !opened) {
    err << opened.error().message << "\n";
    return kExitFailed;
  }
  const Status started = start();
  if (!started) {
    err << started.error().message << "\n";
    stopParts("a part could not be started");
  }
  supervise();
  bool fetched = true;
  for (Part& part : parts_) {
    if (Status got = fetch(part); !got) {
      fetched = false;
      say("flip_launch: part " + std::to_string(part.number) + "'s run directory stays on " +
          part.host.address + " at " + part.remote_dir + ": " + got.error().message);
    }
  }
  merge();
  say("run " + paths_.dir.string() + " across " + std::to_string(parts_.size()) + " hosts:");
  for (const Part& part : parts_) {
    say("  part " + std::to_string(part.number) + " on " + part.host.address + ": exit " +
        std::to_string(part.exit_code) + "; output " + part.log.string());
  }
  if (const auto summary = readJson(paths_.summary())) {
    out_ << summaryTable(*summary) << overloadWarning(*summary, planLead(s_));
  } else {
    say("  no summary.json (the recorder did not write one)");
  }
  if (signal_ != 0) return 128 + signal_;
  if (timed_out_) return 3;
  for (const Part& part : parts_) {
    if (part.exit_code != 0) return part.exit_code;
  }
  if (!started || !fetched || !std::filesystem::exists(paths_.summary())) return kExitFailed;
  return 0;
}

}  // namespace

std::string shellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::vector<std::string> commandOn(const HostEntry& host, const std::string& command) {
  if (!host.ssh.empty()) {
    return {"ssh", "-T", "-o", "BatchMode=yes", "-o", "LogLevel=ERROR", host.ssh, command};
  }
  std::vector<std::string> argv = host.exec;
  argv.insert(argv.end(), {"sh", "-c", command});
  return argv;
}

int runAcrossHosts(const LaunchOptions& options, std::ostream& out, std::ostream& err) {
  const Result<HostsFile> hosts = loadHostsFile(*options.hosts_file);
  if (!hosts) {
    err << hosts.error().message;
    return kExitInvalid;
  }
  LaunchOptions with_hosts = options;
  for (const HostEntry& host : hosts->hosts) with_hosts.peers.push_back(host.address);
  const auto scenario = loadForRun(with_hosts);
  if (!scenario) {
    err << scenario.error().message;
    return kExitInvalid;
  }
  HostsRun run(options, *hosts, *scenario, out);
  return run.execute(err);
}

}  // namespace flip::launch
