// Validation of received samples (pure: no DDS, no clock, no I/O). Every sample a reader takes is
// decoded and checked here; a failed check drops the sample and counts it by reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

#include "flip/protocol/messages.hpp"
#include "flip/protocol/sender_id.hpp"

namespace flip::protocol {

// One outcome per reason a sample is dropped.
enum class SampleCheck : uint8_t {
  kOk = 0,
  kUnknownSender,  // not a FLIP participant of this run, or (trajectories) not an agent
  kKeyMismatch,    // agent_id differs from the sending agent's own id
  kStaleSequence,  // sequence (seq, tick or version) not newer than the last accepted one
  kBadSize,        // inconsistent sizes (coefficients != 18 x pieces, formation not 3 per agent)
  kOversized,      // more pieces, agents, bytes or characters than ValidationParams allows
  kNonFinite,      // a NaN or infinity in a numeric field
  kBadDuration,    // a piece duration outside [kMinPieceDuration, kMaxPieceDuration], or < 0
  kBadTime,        // a start or event time far from the receiver's clock, or negative
  kBadValue,       // an unknown enum value, an id out of range, or an impossible quantity
  kContested,      // another writer speaks for this agent and is still publishing (SourceArbiter)
  kRepeat,         // the same sequence as the last accepted one: a deliberate repeat of a sample
                   // already taken (agents resend urgent plans), dropped but not a rejection
  kUnauthorized,   // a participant of the run whose role may not publish this topic
};
inline constexpr size_t kSampleCheckCount = 13;
const char* toString(SampleCheck check);

struct ValidationParams {
  // Agents in the run: trajectories must come from participant indices below this and ids in
  // other messages must be below it. 0 accepts any agent id (tools that do not know the run).
  uint32_t agent_count = 0;
  // Participants in the run: other topics must come from indices below this; 0 = any FLIP index.
  uint32_t participant_count = 0;
  // Largest trajectory accepted, in pieces. Raise only with planning::Trajectory::kMaxPieces.
  int max_pieces = planning::Trajectory::kMaxPieces;
  // s: a trajectory may start at most this far after the receiver's sim clock (plan lead plus
  // delays); raise for very long emulated latencies.
  double max_start_lead_s = 10.0;
  // s: and at most this far before it; older plans are stale junk, not a slow network.
  double max_start_lag_s = 60.0;
  // Bytes of an OctoMap binary; 64 MiB holds a 0.05 m map of a 200 m x 200 m x 20 m forest.
  size_t max_map_bytes = size_t{64} << 20;
  // Entries in ground truth and formations; raise above 1024 agents.
  size_t max_agents = 1024;
  size_t max_text = 256;  // characters in Event::detail and ObstacleMap::source
};

// Counts of accepted and dropped samples (a snapshot; readers keep them atomically).
struct RejectionCounts {
  uint64_t accepted = 0;
  std::array<uint64_t, kSampleCheckCount> by_reason{};  // index = SampleCheck; [kOk] unused

  uint64_t rejected() const;  // every drop but kRepeat
  uint64_t repeats() const { return of(SampleCheck::kRepeat); }
  uint64_t of(SampleCheck check) const { return by_reason[static_cast<size_t>(check)]; }
  RejectionCounts& operator+=(const RejectionCounts& other);
};

// Which participants may publish a topic (RunLayout indices). A guard against bugs and
// misconfigured tools; authentication is DDS-Security's job.
enum class PublisherRole : uint8_t {
  kAnyone,  // any FLIP participant of the run
  kAgents,  // agents only (trajectories; each its own id, checked as kKeyMismatch)
  kWorld,   // the world only (clock, ground truth, map, events, commands)
};

// Sender admission: kUnknownSender unless a FLIP participant of the run, kUnauthorized unless its
// role may publish the topic. With agent_count 0 (a tool that does not know the run) every FLIP
// participant may publish everything.
SampleCheck checkSender(const std::optional<SenderId>& sender, PublisherRole role,
                        const ValidationParams& params);

// Shape of a trajectory on the wire, checked before anything is copied.
SampleCheck checkTrajectoryShape(size_t pieces, size_t coefficient_values,
                                 const ValidationParams& params);

// Content checks of decoded samples. `receiver_now` is the receiver's sim time in s, or NaN when
// it has no clock yet (the start-time window is then skipped). Sequences are checked separately.
SampleCheck checkTrajectory(const AgentTrajectory& sample, const SenderId& sender,
                            double receiver_now, const ValidationParams& params);
SampleCheck checkClock(const ClockTick& sample, const ValidationParams& params);
SampleCheck checkGroundTruth(const GroundTruth& sample, const ValidationParams& params);
SampleCheck checkObstacleMap(const ObstacleMap& sample, const ValidationParams& params);
SampleCheck checkEvent(const Event& sample, const ValidationParams& params);
SampleCheck checkCommand(const Command& sample, const ValidationParams& params);

// Newest accepted sequence per writer (writer = a 16-byte DDS GUID, here hashed to 64 bits by the
// caller). A restarted process writes with a new GUID, so its sequence starts afresh. Bounded
// against forged samples: at most max_writers are remembered (a new one beyond that replaces the
// one accepted longest ago, so a flood of GUIDs cannot grow the table), and a sequence more than
// max_jump ahead of the last accepted one is kBadValue (one sample with a huge number cannot lock
// its writer out; legitimate gaps are lost samples, far fewer).
class SequenceTracker {
 public:
  static constexpr size_t kDefaultMaxWriters = 4096;
  static constexpr uint64_t kDefaultMaxJump = uint64_t{1} << 20;
  explicit SequenceTracker(size_t max_writers = kDefaultMaxWriters,
                           uint64_t max_jump = kDefaultMaxJump)
      : max_writers_(max_writers), max_jump_(max_jump) {}

  // kOk and remembers `seq` if it is newer than the last accepted one of `writer` (by at most
  // max_jump); kRepeat if it is that one; kStaleSequence if older; kBadValue if too far ahead.
  SampleCheck admit(uint64_t writer, uint64_t seq);
  size_t writers() const { return last_.size(); }

 private:
  struct Entry {
    uint64_t seq = 0;
    uint64_t accepted_at = 0;  // admission counter when last accepted
  };
  size_t max_writers_;
  uint64_t max_jump_;
  uint64_t admissions_ = 0;
  std::map<uint64_t, Entry> last_;
};

// Which writer speaks for a key (an agent id's trajectories). The first writer heard keeps the key
// while it publishes; another one (a restarted agent process, or a participant claiming the
// agent's index) takes over only once the current writer has been silent for `takeover_after_ns`.
// Without authentication no receiver can tell a restart from an impostor; this rule keeps the
// agent that is flying, and never lets two writers' samples interleave.
class SourceArbiter {
 public:
  explicit SourceArbiter(int64_t takeover_after_ns) : takeover_after_ns_(takeover_after_ns) {}
  // kOk (and `writer` now speaks for `key`, heard at `now_ns`) or kContested.
  SampleCheck admit(uint32_t key, uint64_t writer, int64_t now_ns);
  uint64_t takeovers() const { return takeovers_; }

 private:
  struct Speaker {
    uint64_t writer = 0;
    int64_t last_ns = 0;
  };
  int64_t takeover_after_ns_;
  std::map<uint32_t, Speaker> speakers_;
  uint64_t takeovers_ = 0;
};

}  // namespace flip::protocol
