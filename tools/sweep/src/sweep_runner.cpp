// The sweep's flight queue: start, watch, record, report progress, stop on a signal.
#include "flip/sweep/sweep_runner.hpp"

#include "flip/launch/blocked_signals.hpp"
#include "flip/launch/process_group.hpp"
#include "flip/launch/run_files.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>

namespace flip::sweep {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string minutes(double s) {
  char text[32];
  if (s < 60.0) {
    std::snprintf(text, sizeof text, "%.0f s", s);
  } else {
    std::snprintf(text, sizeof text, "%.0f min %02.0f s", std::floor(s / 60.0), std::fmod(s, 60.0));
  }
  return text;
}

// "goal 20/20, collisions 0, e_dist 0.107" from a summary, or why there is none.
std::string brief(const std::optional<nlohmann::json>& summary) {
  if (!summary || !summary->is_object()) return "no summary.json";
  auto num = [&summary](const char* key) {
    const nlohmann::json& s = *summary;
    return s.contains(key) && s[key].is_number() ? s[key].get<double>() : std::nan("");
  };
  char text[160];
  std::snprintf(text, sizeof text, "goal %.0f/%.0f, collisions %.0f, e_dist %.3f",
                num("agents_reached_goal"), num("normal_agents"),
                num("collisions_obstacle") + num("collisions_agent"), num("e_dist_normal_mean"));
  return text;
}

struct Flight {
  const scenario::SweepRun* run = nullptr;
  Clock::time_point started;
  double deadline_s = 0.0;  // since started: the watchdog stops it then
  bool watchdog_fired = false;
  bool stop_sent = false;
  Clock::time_point stop_sent_at;
};

class Runner {
 public:
  Runner(SweepDir& dir, const std::vector<scenario::SweepRun>& runs, const RunnerParams& p,
         std::ostream& out)
      : dir_(dir), runs_(runs), p_(p), out_(out) {}

  RunnerReport execute() {
    const std::vector<const scenario::SweepRun*> pending =
        pendingRuns(runs_, dir_, p_.retry_failed, p_.only);
    queue_.assign(pending.begin(), pending.end());
    if (const Status opened = group_.open(); !opened) {
      out_ << "flip_sweep: " << opened.error().message << "\n";
      report_.failed = countFailed();
      report_.remaining = static_cast<int>(pending.size());
      return report_;
    }
    out_ << "sweep: " << runs_.size() << " runs, " << dir_.records().size() << " already recorded, "
         << pending.size() << " to fly, " << p_.jobs << " at a time\n"
         << std::flush;
    while ((!queue_.empty() && report_.signal == 0) || !flights_.empty()) {
      while (report_.signal == 0 && !queue_.empty() &&
             flights_.size() < static_cast<size_t>(p_.jobs)) {
        start(queue_.front());
        queue_.pop_front();
      }
      const int sig = signals_.wait(0.2);
      if (launch::isStopSignal(sig) && report_.signal == 0) {
        report_.signal = sig;
        out_ << "\nflip_sweep: signal " << sig << ": stopping " << flights_.size()
             << " running flight(s); --resume flies them again\n"
             << std::flush;
        for (auto& [index, flight] : flights_) stop(index, flight);
      }
      for (std::size_t index : group_.reap()) finish(index);
      watch();
      if (since(last_progress_) >= p_.progress_period_s) progress();
    }
    group_.killAll(5.0);
    report_.failed = countFailed();
    report_.remaining = static_cast<int>(pendingRuns(runs_, dir_, false, p_.only).size());
    report_.wall_s = since(started_);
    return report_;
  }

 private:
  void start(const scenario::SweepRun* run) {
    if (Status cleared = dir_.clearRun(run->id); !cleared) {
      out_ << cleared.error().message << "\n";
    }
    launch::ChildSpec spec;
    spec.name = run->id;
    spec.binary = p_.launch_bin;
    spec.log = dir_.runLog(run->id);
    spec.args = {"run", run->base.string()};
    for (const scenario::Override& o : run->overrides()) {
      spec.args.push_back("--set");
      spec.args.push_back(o.path + "=" + o.value);
    }
    spec.args.insert(spec.args.end(), {"--out", dir_.runDir(run->id).string(), "--quiet"});
    const double limit = p_.timeout_s.value_or(run->scenario_timeout_s);
    if (p_.timeout_s) {
      spec.args.push_back("--timeout");
      spec.args.push_back(std::to_string(*p_.timeout_s));
    }
    const Result<std::size_t> index = group_.spawn(spec);
    if (!index) {
      record({run->id, RunStatus::kFailed, -1, 0.0,
              "flip_launch did not start: " + index.error().message});
      return;
    }
    flights_[*index] = Flight{run, Clock::now(), limit + p_.watchdog_margin_s};
  }

  void stop(std::size_t index, Flight& flight) {
    if (flight.stop_sent || !group_.running(index)) return;
    group_.terminate(index);
    flight.stop_sent = true;
    flight.stop_sent_at = Clock::now();
  }

  // The watchdog, and SIGKILL for a flip_launch that ignores its stop.
  void watch() {
    for (auto& [index, flight] : flights_) {
      if (!flight.stop_sent && since(flight.started) > flight.deadline_s) {
        flight.watchdog_fired = true;
        out_ << "\nflip_sweep: " << flight.run->id << " ran past its timeout by "
             << p_.watchdog_margin_s << " s: stopping it\n";
        stop(index, flight);
      } else if (flight.stop_sent && since(flight.stop_sent_at) > p_.stop_grace_s &&
                 group_.running(index)) {
        group_.killScheduled(index);
      }
    }
  }

  void finish(std::size_t index) {
    const auto it = flights_.find(index);
    if (it == flights_.end()) return;
    const Flight flight = it->second;
    flights_.erase(it);
    const launch::ProcessRecord& rec = group_.records()[index];
    if (report_.signal != 0 && !flight.watchdog_fired) return;  // interrupted: no record
    RunRecord r;
    r.id = flight.run->id;
    r.exit_code = rec.signal != 0 ? -1 : rec.exit_code;
    r.wall_s = since(flight.started);
    const std::optional<nlohmann::json> summary =
        launch::readJson(dir_.runDir(flight.run->id) / "summary.json");
    if (flight.watchdog_fired) {
      r.status = RunStatus::kTimedOut;
      r.reason = "flip_launch ran past its timeout; the sweep stopped it";
    } else if (rec.signal != 0) {
      r.status = RunStatus::kFailed;
      r.reason = "flip_launch ended by signal " + std::to_string(rec.signal);
    } else if (rec.exit_code == 0) {
      r.status = summary ? RunStatus::kOk : RunStatus::kFailed;
      if (!summary) r.reason = "no summary.json";
    } else if (rec.exit_code == 3) {
      r.status = RunStatus::kTimedOut;
      r.reason = "the flight hit its wall timeout";
    } else {
      r.status = RunStatus::kFailed;
      r.reason = rec.exit_code == 1 ? "a process crashed or failed to start (processes.json)"
                                    : "flip_launch exit code " + std::to_string(rec.exit_code);
    }
    record(r);
    if (p_.tty) out_ << "\r\033[K";
    out_ << "[" << (countRecorded()) << "/" << runs_.size() << "] " << r.id << " "
         << toString(r.status) << " in " << minutes(r.wall_s) << ": "
         << (r.status == RunStatus::kOk ? brief(summary) : r.reason) << "\n";
    durations_.push_back(r.wall_s);
    progress();
  }

  void record(const RunRecord& r) {
    if (Status s = dir_.record(r); !s) out_ << s.error().message << "\n";
    ++report_.flown;
    if (r.status == RunStatus::kOk) ++report_.ok;
    if (p_.after_each) p_.after_each();
  }

  int countFailed() const {
    int failed = 0;
    for (const auto& [id, r] : dir_.records()) failed += r.status != RunStatus::kOk ? 1 : 0;
    return failed;
  }

  std::size_t countRecorded() const { return dir_.records().size(); }

  void progress() {
    last_progress_ = Clock::now();
    const std::size_t left = queue_.size() + flights_.size();
    std::string eta = "-";
    if (!durations_.empty()) {
      double sum = 0.0;
      for (double d : durations_) sum += d;
      eta = "~" + minutes(sum / static_cast<double>(durations_.size()) * static_cast<double>(left) /
                          p_.jobs);
    }
    char line[200];
    std::snprintf(line, sizeof line,
                  "sweep: %zu/%zu done, %d failed, %zu running, %s elapsed, %s left",
                  countRecorded(), runs_.size(), countFailed(), flights_.size(),
                  minutes(since(started_)).c_str(), eta.c_str());
    if (p_.tty) {
      out_ << "\r\033[K" << line << std::flush;
    } else {
      out_ << line << "\n" << std::flush;
    }
  }

  SweepDir& dir_;
  const std::vector<scenario::SweepRun>& runs_;
  const RunnerParams& p_;
  std::ostream& out_;
  launch::BlockedSignals signals_;
  launch::ProcessGroup group_;
  std::deque<const scenario::SweepRun*> queue_;
  std::map<std::size_t, Flight> flights_;
  std::vector<double> durations_;
  RunnerReport report_;
  Clock::time_point started_ = Clock::now();
  Clock::time_point last_progress_ = Clock::now();
};

}  // namespace

std::vector<const scenario::SweepRun*> pendingRuns(const std::vector<scenario::SweepRun>& runs,
                                                   const SweepDir& dir, bool retry_failed,
                                                   const std::optional<std::regex>& only) {
  std::vector<const scenario::SweepRun*> pending;
  for (const scenario::SweepRun& run : runs) {
    if (only && !std::regex_search(run.id, *only)) continue;
    const auto it = dir.records().find(run.id);
    if (it == dir.records().end() || (retry_failed && it->second.status != RunStatus::kOk)) {
      pending.push_back(&run);
    }
  }
  return pending;
}

RunnerReport runSweep(SweepDir& dir, const std::vector<scenario::SweepRun>& runs,
                      const RunnerParams& params, std::ostream& out) {
  return Runner(dir, runs, params, out).execute();
}

}  // namespace flip::sweep
