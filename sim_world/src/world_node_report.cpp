// flip_world's reporting: log lines on stdout, rate-limited event lines, the status line every
// 10 wall seconds (everything dropped or late), the last line of a flight, and ready.json.
#include "flip/sim_world/world_node.hpp"

#include "log_line.hpp"

#include <sys/resource.h>

#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace flip::sim_world {

double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void line(const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::fputs("flip_world: ", stdout);
  std::vfprintf(stdout, format, args);
  std::fputc('\n', stdout);
  std::fflush(stdout);
  va_end(args);
}

void WorldNode::logEvent(const protocol::Event& e) {
  if (!event_lines_.allow(wall())) {
    return;
  }
  char other[24] = "";
  if (e.kind == protocol::EventKind::kCollisionAgent) {
    std::snprintf(other, sizeof(other), "-%u", e.other_id);
  }
  char until[40] = "";
  if (e.end_time > e.sim_time) {
    std::snprintf(until, sizeof(until), " until %.2f s", e.end_time);
  }
  line("event %.2f s %s agent %u%s %s%s value %.3f at (%.2f, %.2f, %.2f)", e.sim_time,
       toString(e.kind), e.agent_id, other, e.detail.c_str(), until, e.value, e.position.x(),
       e.position.y(), e.position.z());
}

bool WorldNode::writeReady(double discovery_s) {
  namespace fs = std::filesystem;
  const fs::path dir(options_.run_dir);
  const fs::path tmp = dir / ".ready.json.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    char text[160];
    std::snprintf(text, sizeof(text), "{\"agents_matched\": %d, \"discovery_s\": %.3f}\n",
                  scenario_.agents.count, discovery_s);
    out << text;
    if (!out.flush()) {
      line("cannot write %s", tmp.c_str());
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, dir / "ready.json", ec);
  if (ec) {
    line("cannot rename %s to ready.json: %s", tmp.c_str(), ec.message().c_str());
    return false;
  }
  return true;
}

void WorldNode::logStatus(bool flying) {
  const double now = wall();
  if (now < next_status_) {
    return;
  }
  next_status_ = now + kStatusPeriodS;
  const double cpu = processCpuSeconds();
  const double cpu_share = now > status_wall_ ? (cpu - process_cpu0_) / (now - status_wall_) : 0.0;
  process_cpu0_ = cpu;
  status_wall_ = now;
  const protocol::NetworkCounters net = participant_->networkCounters();
  const uint64_t rejected = participant_->rejections().rejected();
  const uint64_t dropped = sim_->tracks().counters().dropped();
  if (!flying) {
    const ReadyCheck r = sim_->ready(false);
    line("discovering %.0f s: %s, participants %u, ground-truth readers %u", now - wall0_,
         r.summary().c_str(), participant_->discoveredParticipants(),
         ground_truth_->matchedReaders());
    return;
  }
  const CollisionCounts& c = sim_->collisions().counts();
  const double tick_ms =
      tick_count_ > 0 ? 1e3 * tick_cpu_s_ / static_cast<double>(tick_count_) : 0.0;
  line(
      "status sim %.2f s  rtf %.2f (target %.2f, overall %.2f)  agents up %u/%d  collisions %llu "
      "(obstacle %llu, agent %llu, open %zu)  tick cpu %.3f ms  process cpu %.1f%%  dropped: "
      "network %llu, rejected %llu, world %llu  late ticks %llu  lockstep %llu/%llu timed out  "
      "log lines suppressed %llu",
      sim_->now(), rate_.window(now, sim_->now()), clockRate(), rate_.overall(now, sim_->now()),
      sim_->tracks().upCount(), scenario_.agents.count,
      static_cast<unsigned long long>(c.obstacle) + static_cast<unsigned long long>(c.agent),
      static_cast<unsigned long long>(c.obstacle), static_cast<unsigned long long>(c.agent),
      sim_->collisions().open(), tick_ms, 100.0 * cpu_share,
      static_cast<unsigned long long>(net.total.dropped()),
      static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(dropped),
      static_cast<unsigned long long>(pacer_->lateTicks()),
      static_cast<unsigned long long>(gate_->timeouts()),
      static_cast<unsigned long long>(gate_->instants()),
      static_cast<unsigned long long>(event_lines_.suppressed()));
  tick_cpu_s_ = 0.0;
  tick_count_ = 0;
}

void WorldNode::finishRun(const char* reason) {
  sim_->finish(pending_events_);
  publishEvents(pending_events_);
  protocol::Command stop;
  stop.kind = protocol::CommandKind::kStop;
  stop.sim_time = sim_->now();
  publishCommand(stop);
  publishClock(false);
  const double now = wall();
  const CollisionCounts& c = sim_->collisions().counts();
  line(
      "flight over (%s) at sim %.2f s after %.1f wall s: achieved rtf %.3f, collisions obstacle "
      "%llu agent %llu, late ticks %llu, lockstep timeouts %llu, trajectories dropped %llu, "
      "samples rejected %llu, datagrams dropped %llu, publish failures %llu, clock slowdowns %llu "
      "(rate %.3f at the end, asked %.3f)",
      reason, sim_->now(), now - start_wall_, rate_.overall(now, sim_->now()),
      static_cast<unsigned long long>(c.obstacle), static_cast<unsigned long long>(c.agent),
      static_cast<unsigned long long>(pacer_->lateTicks()),
      static_cast<unsigned long long>(gate_->timeouts()),
      static_cast<unsigned long long>(sim_->tracks().counters().dropped()),
      static_cast<unsigned long long>(participant_->rejections().rejected()),
      static_cast<unsigned long long>(participant_->networkCounters().total.dropped()),
      static_cast<unsigned long long>(publish_failures_),
      static_cast<unsigned long long>(governor_ ? governor_->slowdowns() : 0), clockRate(),
      scenario_.world.clock.real_time_factor);
}

}  // namespace flip::sim_world
