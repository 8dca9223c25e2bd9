// flip_world's restarts: the checkpoint a run that schedules a world restart keeps in its run
// directory, and a restarted world (--resume) taking it up (docs/runtime.md, "World and recorder
// restarts").
#include "flip/sim_world/world_checkpoint.hpp"
#include "flip/sim_world/world_node.hpp"

#include "log_line.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace flip::sim_world {
namespace {

constexpr double kCheckpointPeriodS = 0.25;  // wall s: what a restart may miss of the last moments
// Wall s a restarted world waits for every publishing agent's first trajectory: discovery of the
// new participant takes seconds at 60 agents, and agents publish every replanning period.
constexpr double kFreshTracksWaitS = 15.0;
constexpr double kFreshTracksPollS = 0.05;
constexpr const char* kCheckpointFile = "world_state.json";
// A checkpoint has one track per agent; this bounds a damaged or planted file's read.
constexpr std::streamoff kMaxCheckpointBytes = 64LL << 20;

}  // namespace

void WorldNode::checkpointIfDue() {
  if (!checkpoints_ || wall() - last_checkpoint_wall_ < kCheckpointPeriodS) return;
  last_checkpoint_wall_ = wall();
  WorldCheckpoint c;
  c.sim = sim_->snapshot();
  c.sim_time = sim_->now();
  c.wall_s = wall();
  c.real_time_factor = scenario_.world.clock.real_time_factor;
  c.event_seq = event_seq_;
  c.command_seq = command_seq_;
  c.clock_tick = clock_tick_;
  const std::filesystem::path dir(options_.run_dir);
  const std::filesystem::path tmp = dir / ".world_state.json.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << toJson(c);
    if (!out.flush()) {
      line("cannot write %s", tmp.c_str());
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, dir / kCheckpointFile, ec);
  if (ec) line("cannot rename %s: %s", tmp.c_str(), ec.message().c_str());
}

bool WorldNode::resumeFromCheckpoint() {
  const std::filesystem::path path = std::filesystem::path(options_.run_dir) / kCheckpointFile;
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  if (size < 0 || size > kMaxCheckpointBytes) {
    line("cannot resume: %s is missing, unreadable or over 64 MiB", path.c_str());
    return false;
  }
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  const Result<WorldCheckpoint> c = checkpointFromJson(
      text.str(), static_cast<size_t>(scenario_.agents.count), path.filename().string());
  if (!c) {
    line("cannot resume: %s", c.error().message.c_str());
    return false;
  }
  const uint64_t next = resumeTick(*c, wall(), scenario_.world.clock.tick_hz);
  std::vector<protocol::Command> reissued;
  sim_->resume(c->sim, next, reissued);
  // The commands' history again, with the numbers the first world gave them: agents that have a
  // number already skip it, a later joiner gets the whole history.
  protocol::Command start;
  start.kind = protocol::CommandKind::kStart;
  publishCommand(start);
  for (const protocol::Command& command : reissued) publishCommand(command);
  if (command_seq_ != c->command_seq) {
    line("warning: the history numbers %u commands, the checkpoint %u", command_seq_,
         c->command_seq);
  }
  command_seq_ = std::max(command_seq_, c->command_seq);
  event_seq_ = c->event_seq;
  clock_tick_ = c->clock_tick;
  // The bodies move along the agents' newest plans, which the checkpoint does not have: hear every
  // agent that publishes before the first tick.
  const double wait_from = wall();
  std::vector<uint32_t> stale = sim_->staleTracks(c->sim_time);
  while (!stale.empty() && wall() - wait_from < kFreshTracksWaitS) {
    if (!waitUntil(wall() + kFreshTracksPollS)) return false;
    // The swarm's clocks go on meanwhile: judge its trajectories at their time, not the wait's
    // start (else they look ahead of time and are dropped).
    sim_->skipTo(resumeTick(*c, wall(), scenario_.world.clock.tick_hz));
    takeTrajectories();
    stale = sim_->staleTracks(c->sim_time);
  }
  if (!stale.empty()) {
    line(
        "warning: %zu agent(s) sent no trajectory within %.0f s of the resume (the first: %u); "
        "their bodies fly their last known plans",
        stale.size(), kFreshTracksWaitS, stale.front());
  }
  sim_->skipTo(resumeTick(*c, wall(), scenario_.world.clock.tick_hz));
  line(
      "resumed from %s at t = %.2f s (tick %llu): the checkpoint of t = %.2f s, %.2f s of sim "
      "time without a world (no collision checks; %.2f wall s hearing the agents), %zu open "
      "contacts taken up",
      path.c_str(), sim_->now(), static_cast<unsigned long long>(sim_->nextTick()), c->sim_time,
      sim_->now() - c->sim_time, wall() - wait_from, c->sim.open_contacts.size());
  return true;
}

}  // namespace flip::sim_world
