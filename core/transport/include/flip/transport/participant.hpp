// One DDS participant per process: loads the Fast DDS XML profile (user files first, so they can
// override it), sets the run's identity and unicast peers, puts the emulated network under the
// UDPv4 transport, and creates the typed writers and readers of the runtime's topics.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "flip/common/result.hpp"
#include "flip/protocol/link_model.hpp"
#include "flip/protocol/messages.hpp"
#include "flip/protocol/run_layout.hpp"
#include "flip/protocol/sender_id.hpp"
#include "flip/protocol/validation.hpp"
#include "flip/transport/endpoint.hpp"

namespace flip::transport {

// How participants learn each other's readers and writers (docs/dds.md, "Endpoint discovery").
enum class EndpointDiscovery : uint8_t {
  // SEDP, the standard: any DDS (ROS 2 tools, Cyclone DDS) sees the run's topics. Its reliable
  // exchange is per pair of participants: O(N^2) heartbeats and ACKNACKs while a run starts.
  kSimple,
  // Fast DDS STATIC EDP: endpoints come from a catalogue of the run (every participant of the
  // run must use it); no SEDP traffic at all, matching follows participant discovery at once.
  // DDS tools that use SEDP (ROS 2 included) see the participants but none of their topics.
  kStatic,
};
const char* toString(EndpointDiscovery discovery);
std::optional<EndpointDiscovery> endpointDiscoveryFromString(std::string_view name);

// The discovery gates (docs/dds.md, "Discovery gates"): both only touch builtin discovery
// traffic between the run's participants. Zero switches a gate off.
struct DiscoveryGateSettings {
  // Send an unchanged participant announcement to a peer at most once per this interval once it
  // talks endpoint discovery with us, a sixth of it before.
  std::chrono::milliseconds announcement_min_interval{3000};
  // Once user data flows both ways with a peer, one unchanged announcement per this interval
  // (zero: every one the rule above lets through). Our data renews our lease at the peer.
  std::chrono::milliseconds announcement_data_refresh{30000};
  // Suppress SEDP heartbeats to a peer that acknowledged everything they announce, after its
  // first, letting one through per this interval.
  std::chrono::milliseconds heartbeat_refresh{10000};
};

// DDS-Security of one participant (docs/dds.md, "Secured runs"): the builtin PKI-DH
// authentication, Access-Permissions access control and AES-GCM-GMAC crypto plugins over these
// files. Every participant of a secured run uses the same CA and governance.
struct SecurityConfig {
  bool enabled = false;
  std::string identity_ca;           // PEM certificate of the CA that signed every identity
  std::string identity_certificate;  // PEM, this participant's identity
  std::string private_key;           // PEM, its key (mode 0600)
  std::string permissions_ca;        // PEM certificate of the CA that signed the documents below
  std::string governance;            // S/MIME signed governance document (same for the run)
  std::string permissions;           // S/MIME signed permissions of this identity
  // The identity tag (GUID prefix bytes 0..5 under PKI-DH) of every participant of the run and
  // its participant index: readers, discovery and the emulated network know senders by them.
  std::vector<std::pair<protocol::IdentityTag, uint32_t>> identities;
};

struct ParticipantConfig {
  // DDS domain of the run; the launcher gives every run its own so runs never see each other.
  // With the shipped profile (500 ports per domain) at most 115.
  uint32_t domain_id = 0;
  // This process's index in the run (RunLayout: agents first). Its DDS participant id, which
  // sets its ports, is its slot on its host (the index itself on one host). Must be below
  // participant_count.
  uint32_t participant_index = 0;
  // Participants in the run; the unicast initial peers are indices 0..participant_count-1.
  // At most 245 per host with the shipped profile.
  uint32_t participant_count = 1;
  // Agents in the run (indices 0..agent_count-1). Readers drop trajectories from anyone else.
  uint32_t agent_count = 0;
  // Participant name shown by DDS tools, e.g. "flip_agent_7".
  std::string name = "flip";
  // Extra Fast DDS XML loaded before the built-in profile, so its profiles of the same names win
  // (FASTRTPS_DEFAULT_PROFILES_FILE and ./DEFAULT_FASTRTPS_PROFILES.xml are loaded before it).
  std::string profile_file;
  // Participant profile to use; change only with your own XML.
  std::string participant_profile = "flip_participant";
  // The IPv4 address of each host of a run that spans hosts, in part order (protocol::HostLayout:
  // agents split into contiguous blocks, the world, recorder and tools on the first). Empty: one
  // host on loopback. Each participant binds its host's address (replacing the profile's
  // interface whitelist), takes its slot on that host as its participant id and has every other
  // participant's host and slot as initial peers.
  std::vector<std::string> hosts;
  // GUID prefix nonce; 0 derives one from the pid and the clock (a restart is a new participant).
  uint32_t incarnation = 0;
  // SEDP or the run's static catalogue. With kStatic the DDS participant name is fixed by the
  // index ("flip_participant_<index>"): the catalogue is looked up by name.
  EndpointDiscovery endpoint_discovery = EndpointDiscovery::kSimple;
  // Impairment of every datagram this process receives (off by default).
  protocol::NetworkEmulation emulation;
  // Thinning of Fast DDS 2.9's repeated discovery traffic (docs/dds.md, "Discovery gates").
  DiscoveryGateSettings gates;
  // Directory for this participant's RTPS census (docs/dds.md, "RTPS census"); empty = no census
  // layer at all.
  std::string census_dir;
  // Sample checks of this process's readers; agent_count and participant_count are filled from
  // the fields above when left 0.
  protocol::ValidationParams validation;
  // DDS-Security; off by default.
  SecurityConfig security;
  // Sink for the transport's rate-limited warnings (dropped samples); empty = stderr.
  std::function<void(std::string_view)> log;
};

// The well-known UDP ports of one participant index in a domain (from the profile's port
// parameters): where its discovery and heartbeats, and its user data, arrive.
struct ParticipantPorts {
  uint32_t metatraffic = 0;
  uint32_t user_data = 0;
};

// Errors name the field: "participant_index: 7 is not below participant_count 5".
Status checkParticipantConfig(const ParticipantConfig& config);

namespace detail {
struct ParticipantCore;
}

class Participant {
 public:
  // Creates the participant (discovery starts at once). Errors name the cause, e.g.
  // "participant 3 in domain 4: could not create (ports in use by another run?)".
  static Result<std::unique_ptr<Participant>> create(const ParticipantConfig& config);
  // Test tools only (flip_hostile, impersonation tests): as create(), but the GUID prefix claims
  // participant index `claimed_index` instead of config.participant_index.
  static Result<std::unique_ptr<Participant>> createClaiming(const ParticipantConfig& config,
                                                             uint32_t claimed_index);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // One writer or reader of T's topic (AgentTrajectory, ClockTick, GroundTruth, ObstacleMap,
  // Event, Command; RawTrajectory for writers). Endpoints keep the participant's DDS entities
  // alive, so they may outlive this object.
  template <typename T>
  Result<std::unique_ptr<Writer<T>>> createWriter();
  template <typename T>
  Result<std::unique_ptr<Reader<T>>> createReader();

  // Blocks until any reader of this participant has data, wake() is called, or the timeout.
  // One thread at a time; take from every reader afterwards (a reader's condition stays set
  // until its samples are taken).
  WaitResult waitForData(std::chrono::nanoseconds timeout);
  // Wakes every waitForData() and Reader::wait() of this participant, now and from then on
  // (sticky: meant for shutdown). Not async-signal-safe: call it from the main loop.
  void wake();

  // Remote FLIP participants of this domain currently alive (discovered, not lost).
  uint32_t discoveredParticipants() const;
  std::vector<uint32_t> discoveredIndices() const;  // their participant indices, ascending

  protocol::NetworkCounters networkCounters()
      const;  // emulated network, this process's receive side
  protocol::RejectionCounts rejections()
      const;  // validation, summed over this participant's readers
  protocol::NetworkStats networkStats() const;  // both, in the compact form trajectories carry

  // Replaces the impairment at run time; link states restart.
  Status setEmulation(const protocol::NetworkEmulation& emulation);
  // The run's sim time as this process last saw it: it decides which windowed link rules
  // (LinkRule::from_s, until_s) are in force. Processes call it as their clock advances.
  void setSimTime(double now);
  // This process has seen the run's clock running (sticky; cheap to repeat): impairments that
  // wait for the clock (NetworkEmulation::from_clock_start) apply from now on.
  void clockStarted();

  const ParticipantConfig& config() const;
  // The prefix Fast DDS uses: the FLIP prefix, or under security the one PKI-DH derived.
  protocol::GuidPrefix guidPrefix() const;
  // Ports of participant `index` of this run on its host (its slot's ports in this domain).
  ParticipantPorts portsOf(uint32_t index) const;

 private:
  explicit Participant(std::shared_ptr<detail::ParticipantCore> core);
  static Result<std::unique_ptr<Participant>> make(const ParticipantConfig& config,
                                                   uint32_t prefix_index);
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace flip::transport
