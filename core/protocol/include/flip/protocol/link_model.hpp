// Emulated network links (pure: no DDS, no clock): per link sender -> receiver, a latency with
// jitter, independent loss and Gilbert-Elliott bursty loss, deterministic in (seed, link, channel).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "flip/common/result.hpp"

namespace flip::protocol {

inline constexpr uint32_t kAnyParticipant = 0xFFFFFFFFu;

struct LinkParams {
  // s, mean one-way delay added to every datagram; 0 = none. 0.1 models a congested Wi-Fi hop.
  double latency_mean_s = 0.0;
  // s, standard deviation of a normal added to the mean (truncated at 0); like netem it can
  // reorder datagrams when it exceeds the gap between them.
  double latency_jitter_s = 0.0;
  // Probability in [0, 1] that a datagram is dropped, independently of the others.
  double loss = 0.0;
  // Gilbert-Elliott bursts: per datagram, P(good -> bad); 0 = no bursts.
  double burst_enter = 0.0;
  // Per datagram, P(bad -> good); the mean burst lasts 1 / burst_exit datagrams.
  double burst_exit = 1.0;
  // Loss probability while in the bad state (1 = every datagram of a burst is lost).
  double burst_loss = 1.0;
  // true: a datagram never overtakes an earlier one of the same link (jitter only delays, as on
  // a real link, and a CPU stall that bunches datagrams cannot reorder them); false: netem-like
  // reordering when the jitter exceeds the gap (DDS then drops the older best-effort sample).
  bool keep_order = true;

  bool impaired() const;
  // Long-run fraction of datagrams lost, from the parameters.
  double expectedLoss() const;
};

// Errors name the field: "latency_jitter_s: must be finite and >= 0, got -1".
Status checkLinkParams(const LinkParams& params);

// Parameters for links matching from -> to (participant indices, or kAnyParticipant), while the
// run's sim clock is in [from_s, until_s) (NetworkEmulator::setSimTime); outside that window the
// link falls to the next matching rule. The default window is the whole run.
struct LinkRule {
  uint32_t from = kAnyParticipant;
  uint32_t to = kAnyParticipant;
  LinkParams params;
  double from_s = -std::numeric_limits<double>::infinity();
  double until_s = std::numeric_limits<double>::infinity();
  // Sorted participant indices; non-empty: that side is this group (from / to are ignored). A
  // partition is two rules between its groups.
  std::vector<uint32_t> from_group;
  std::vector<uint32_t> to_group;

  bool matches(uint32_t sender, uint32_t receiver, double now) const {
    return sideMatches(from, from_group, sender) && sideMatches(to, to_group, receiver) &&
           now >= from_s && now < until_s;
  }
  // kAnyParticipant without a group: the side matches every participant.
  bool wildcardFrom() const { return from == kAnyParticipant && from_group.empty(); }
  bool wildcardTo() const { return to == kAnyParticipant && to_group.empty(); }

 private:
  static bool sideMatches(uint32_t one, const std::vector<uint32_t>& group, uint32_t index) {
    if (!group.empty()) return std::binary_search(group.begin(), group.end(), index);
    return one == kAnyParticipant || one == index;
  }
};

struct NetworkEmulation {
  bool enabled = false;            // false: every datagram passes untouched (still counted)
  uint64_t seed = 1;               // scenario seed; each link derives its own stream from it
  LinkParams defaults;             // every link no rule matches
  std::vector<LinkRule> rules;     // first match wins; e.g. {3, kAny, loss 1} cuts agent 3 off
  bool impair_metatraffic = true;  // false: discovery and heartbeats pass unimpaired
  bool impair_foreign = false;     // true: also impair datagrams from non-FLIP participants
  // true: every datagram passes untouched (still counted) until NetworkEmulator::clockStarted():
  // discovery runs on clean links and only the flight is impaired.
  bool from_clock_start = false;
  // The simulator's participant (the world: the agents' bodies, the clock, the ground truth).
  // Neither the defaults nor a rule with a wildcard on its side apply to its links, only a rule
  // that names it: a body flies the plan its agent made, whatever the radio delivers to others.
  std::optional<uint32_t> simulator;

  // The first rule matching from -> to at sim time `now` (its index), or -1 for none.
  int ruleFor(uint32_t from, uint32_t to, double now) const;
  // That rule's parameters; without one the defaults, or no impairment on a simulator link.
  const LinkParams& paramsFor(uint32_t from, uint32_t to, double now = 0.0) const;
};
Status checkNetworkEmulation(const NetworkEmulation& emulation);

// What DDS traffic a datagram belongs to: discovery/heartbeats, or user data.
enum class Channel : uint8_t { kMetatraffic = 0, kUserData = 1 };

struct Verdict {
  bool drop = false;       // the datagram is lost
  bool burst = false;      // lost in a Gilbert-Elliott burst (else independently)
  double delay_s = 0.0;    // s to hold it back before delivery (0 = deliver now)
  bool keep_order = true;  // LinkParams::keep_order of its link
};

// One direction of one link on one channel. Two models with the same arguments give the same
// verdict sequence.
class LinkModel {
 public:
  LinkModel(const LinkParams& params, uint64_t seed, uint32_t from, uint32_t to, Channel channel);

  Verdict next();  // verdict for the next datagram on this link
  bool inBurst() const { return bad_; }

 private:
  double uniform();  // [0, 1)
  double normal();   // standard normal (Box-Muller)

  LinkParams params_;
  uint64_t state_[4];
  bool bad_ = false;
  std::optional<double> spare_normal_;
};

struct LinkCounters {
  uint64_t received = 0;       // datagrams seen
  uint64_t dropped_loss = 0;   // dropped independently
  uint64_t dropped_burst = 0;  // dropped in a burst
  uint64_t delayed = 0;        // delivered with a delay > 0
  double delay_sum_s = 0.0;    // s, sum of the delays applied

  uint64_t dropped() const { return dropped_loss + dropped_burst; }
  double delayMean() const {
    return delayed > 0 ? delay_sum_s / static_cast<double>(delayed) : 0.0;
  }
};

struct NetworkCounters {
  LinkCounters total;                          // all senders
  std::map<uint32_t, LinkCounters> by_sender;  // FLIP senders by participant index
  uint64_t foreign = 0;  // datagrams from non-FLIP senders (passed unless impair_foreign)
  uint64_t queued = 0;   // datagrams waiting in the delay queue now
  // Sends this process's discovery gates saved (not losses: copies a peer did not need).
  uint64_t announcements_suppressed = 0;
  uint64_t heartbeats_suppressed = 0;
};

// The receiving side of one process: one LinkModel per (sender, channel). Not thread-safe.
class NetworkEmulator {
 public:
  NetworkEmulator(NetworkEmulation emulation, uint32_t self_index);

  // Verdict for a datagram from `sender` (nullopt = foreign); updates the counters.
  Verdict onDatagram(const std::optional<uint32_t>& sender, Channel channel);
  // The run's sim time, which decides the windowed rules in force (0 until the clock runs).
  void setSimTime(double now) { now_s_ = now; }
  // This process has seen the run's clock start (sticky): impairments apply from now on when
  // NetworkEmulation::from_clock_start.
  void clockStarted() { clock_started_ = true; }
  const NetworkCounters& counters() const { return counters_; }
  const NetworkEmulation& emulation() const { return emulation_; }
  // New parameters; link states restart, counters are kept.
  void reset(NetworkEmulation emulation);

 private:
  LinkModel& model(uint32_t sender, Channel channel);

  NetworkEmulation emulation_;
  uint32_t self_;
  double now_s_ = 0.0;
  bool clock_started_ = false;
  // One model per (sender, channel, rule in force): key (rule + 1) << 33 | sender << 1 | channel.
  std::map<uint64_t, LinkModel> models_;
  NetworkCounters counters_;
};

}  // namespace flip::protocol
