// Participant factory: XML profiles (user first, built-in last), run identity (participant id,
// GUID prefix), unicast peers without multicast, port-range checks, and the emulated UDPv4.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <unistd.h>

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <unordered_map>

#include "flip/protocol/host_layout.hpp"

#include "catalogue_file.hpp"
#include "census_transport.hpp"
#include "discovery_gates.hpp"
#include "flip/common/ipv4.hpp"
#include "gated_transport.hpp"
#include "participant_core.hpp"
#include "static_discovery.hpp"
#include "topic_traits.hpp"

namespace flip::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;

// Loads ./DEFAULT_FASTRTPS_PROFILES.xml and $FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS's own
// rules), then `file`, then the built-in profile: the first profile of a name wins, so users
// override ours. Duplicate-name errors of the built-in load are expected and muted.
Status loadProfiles(const std::string& file) {
  static std::mutex mutex;
  static bool builtin_loaded = false;
  static std::set<std::string> files;
  std::lock_guard<std::mutex> lock(mutex);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (!builtin_loaded) {
    factory->load_profiles();
  }
  if (!file.empty() && files.insert(file).second &&
      factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    return Error{"profile_file: " + file + ": Fast DDS could not load this XML profile file"};
  }
  if (!builtin_loaded) {
    dds::Log::SetCategoryFilter(std::regex("^(?!XMLPARSER)"));
    const std::string xml = detail::kBuiltinProfileXml;
    const bool ok =
        factory->load_XML_profiles_string(xml.c_str(), xml.size()) == ReturnCode_t::RETCODE_OK;
    dds::Log::Flush();
    dds::Log::SetCategoryFilter(std::regex(".*"));
    if (!ok) {
      return Error{"built-in Fast DDS profile: could not be parsed"};
    }
    builtin_loaded = true;
  }
  return Status::success();
}

// The builtin DDS-Security plugins over the run's files (docs/dds.md, "Secured runs").
void addSecurityProperties(dds::DomainParticipantQos& qos, const SecurityConfig& security) {
  auto& p = qos.properties().properties();
  const auto uri = [](const std::string& path) {
    return "file://" + std::filesystem::absolute(path).string();
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back(auth + "identity_ca", uri(security.identity_ca));
  p.emplace_back(auth + "identity_certificate", uri(security.identity_certificate));
  p.emplace_back(auth + "private_key", uri(security.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back(access + "permissions_ca", uri(security.permissions_ca));
  p.emplace_back(access + "governance", uri(security.governance));
  p.emplace_back(access + "permissions", uri(security.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Every security file must be readable: Fast DDS would only say "initialization error".
Status checkSecurityFiles(const SecurityConfig& security) {
  for (const auto& [field, path] :
       {std::pair{"identity_ca", &security.identity_ca},
        std::pair{"identity_certificate", &security.identity_certificate},
        std::pair{"private_key", &security.private_key},
        std::pair{"permissions_ca", &security.permissions_ca},
        std::pair{"governance", &security.governance},
        std::pair{"permissions", &security.permissions}}) {
    if (path->empty()) {
      return Error{std::string("security.") + field + ": empty (a secured run needs every file)"};
    }
    if (access(path->c_str(), R_OK) != 0) {
      return Error{std::string("security.") + field + ": " + *path + " is missing or unreadable"};
    }
  }
  if (security.identities.empty()) {
    return Error{"security.identities: empty (the run's identity tags are needed to know senders)"};
  }
  return Status::success();
}

uint32_t deriveIncarnation() {
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  uint64_t x = (static_cast<uint64_t>(getpid()) << 32) ^ static_cast<uint64_t>(now);
  x ^= x >> 33;
  x *= 0xFF51AFD7ED558CCDull;
  x ^= x >> 33;
  const auto value = static_cast<uint32_t>(x);
  return value == 0 ? 1 : value;
}

frtps::Locator_t udpLocator(const std::string& address, uint32_t port) {
  frtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  frtps::IPLocator::setIPv4(locator, address);
  locator.port = port;
  return locator;
}

protocol::HostLayout hostLayoutOf(const ParticipantConfig& config) {
  return protocol::HostLayout(config.agent_count, config.participant_count, config.hosts);
}

const std::string& ownAddress(const ParticipantConfig& config) {
  return config.hosts[hostLayoutOf(config).partOf(config.participant_index)];
}

uint32_t mostSlotsOnOneHost(const ParticipantConfig& config) {
  const protocol::HostLayout hosts = hostLayoutOf(config);
  uint32_t most = 0;
  for (uint32_t p = 0; p < hosts.partCount(); ++p) most = std::max(most, hosts.slotsOf(p));
  return std::max(most, 1u);
}

// The unicast ports of the participant in `slot` of its host in `domain`.
ParticipantPorts slotPorts(const frtps::PortParameters& p, uint32_t domain, uint32_t slot) {
  const uint32_t base = p.portBase + p.domainIDGain * domain + p.participantIDGain * slot;
  return {base + p.offsetd1, base + p.offsetd3};
}

// (IPv4 << 32 | port) of every participant of the run, its metatraffic and its user unicast
// port -> its index: whom a datagram goes to (the gates count per peer).
std::shared_ptr<const std::unordered_map<uint64_t, uint32_t>> runDestinations(
    const ParticipantConfig& config, const frtps::PortParameters& port) {
  const protocol::HostLayout hosts = hostLayoutOf(config);
  auto table = std::make_shared<std::unordered_map<uint64_t, uint32_t>>();
  for (uint32_t i = 0; i < config.participant_count; ++i) {
    const uint32_t ipv4 = parseIpv4(hosts.addressOf(i)).value_or(0);
    const ParticipantPorts ports = slotPorts(port, config.domain_id, hosts.slotOf(i));
    (*table)[detail::destinationKey(ipv4, ports.metatraffic)] = i;
    (*table)[detail::destinationKey(ipv4, ports.user_data)] = i;
  }
  return table;
}

// Highest port the run uses in its domain must stay inside the domain's range and below 65536.
Status checkPorts(const frtps::PortParameters& port, uint32_t domain, uint32_t count) {
  const uint64_t base = port.portBase + uint64_t{port.domainIDGain} * domain;
  const uint64_t top_offset = std::max(port.offsetd1, port.offsetd3);
  const uint64_t highest = base + top_offset + uint64_t{port.participantIDGain} * (count - 1);
  std::ostringstream why;
  if (highest >= base + port.domainIDGain) {
    const uint64_t fit = (port.domainIDGain - top_offset - 1) / port.participantIDGain + 1;
    why << "participant_count: " << count << " participants overflow domain " << domain
        << "'s ports into the next domain's (domainIDGain " << port.domainIDGain << " fits " << fit
        << "); raise domainIDGain in the profile";
    return Error{why.str()};
  }
  if (highest > 65535) {
    why << "domain_id: " << domain << " with " << count << " participants needs port " << highest
        << " > 65535; use a smaller domain id";
    return Error{why.str()};
  }
  return Status::success();
}

// Stacks the transport layers on every UDPv4 descriptor (bottom up: the census, if on; the
// emulated network; the discovery gates, if on) and applies an interface override.
Status prepareTransports(dds::DomainParticipantQos& qos, const ParticipantConfig& config,
                         const detail::ParticipantCore& core, std::string& self_address) {
  auto& transports = qos.transport().user_transports;
  bool has_udp = false;
  for (auto& descriptor : transports) {
    auto udp = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(descriptor);
    if (!udp) {
      if (config.emulation.enabled) {
        return Error{
            "profile: the emulated network needs UDPv4 user transports only (found another kind)"};
      }
      continue;
    }
    has_udp = true;
    auto copy = std::make_shared<rtps::UDPv4TransportDescriptor>(*udp);
    if (!config.hosts.empty()) {
      copy->interfaceWhiteList = {ownAddress(config)};
    }
    if (self_address.empty()) {
      self_address =
          copy->interfaceWhiteList.empty() ? "0.0.0.0" : copy->interfaceWhiteList.front();
    }
    std::shared_ptr<rtps::TransportDescriptorInterface> layer = copy;
    if (core.census) {
      layer = detail::stackLayer<detail::CensusTransport>(layer, core.census);
    }
    layer = detail::stackLayer<detail::EmulatedTransport>(layer, core.hub);
    if (core.gates) {
      layer = detail::stackLayer<detail::GatedTransport>(layer, core.gates);
    }
    descriptor = layer;
  }
  if (config.emulation.enabled && (!has_udp || qos.transport().use_builtin_transports)) {
    return Error{
        "profile: the emulated network needs useBuiltinTransports=false and a UDPv4 transport"};
  }
  if (self_address.empty()) {
    self_address = config.hosts.empty() ? "127.0.0.1" : ownAddress(config);
  }
  return Status::success();
}

// Participant id, GUID prefix, and (where the profile leaves them empty) the unicast metatraffic
// locator and the run's initial peers. Returns this participant's metatraffic port.
uint32_t setIdentityAndPeers(dds::DomainParticipantQos& qos, const ParticipantConfig& config,
                             const protocol::GuidPrefix& prefix, const std::string& self_address) {
  auto& wire = qos.wire_protocol();
  const frtps::PortParameters& port = wire.port;
  const uint32_t domain = config.domain_id;
  const protocol::HostLayout hosts = hostLayoutOf(config);
  const uint32_t self = config.participant_index;
  wire.participant_id = static_cast<int32_t>(hosts.slotOf(self));
  std::copy(prefix.begin(), prefix.end(), wire.prefix.value);
  auto& builtin = wire.builtin;
  const uint32_t meta_port = port.getUnicastPort(domain, hosts.slotOf(self));
  if (builtin.metatrafficUnicastLocatorList.empty() &&
      builtin.metatrafficMulticastLocatorList.empty()) {
    builtin.metatrafficUnicastLocatorList.push_back(udpLocator(self_address, meta_port));
  }
  if (builtin.initialPeersList.empty()) {
    for (uint32_t i = 0; i < config.participant_count; ++i) {
      if (i != self) {
        builtin.initialPeersList.push_back(
            udpLocator(hosts.addressOf(i), port.getUnicastPort(domain, hosts.slotOf(i))));
      }
    }
  }
  return meta_port;
}

// The catalogue entries of topic T's writer and reader, with the QoS of the profiles this process
// loaded (reliability and durability are what matching compares).
template <typename T>
Status addStaticEndpoints(std::vector<detail::StaticEndpoint>& endpoints) {
  using Traits = detail::TopicTraits<T>;
  namespace xml = eprosima::fastrtps::xmlparser;
  eprosima::fastrtps::PublisherAttributes pub;
  eprosima::fastrtps::SubscriberAttributes sub;
  if (xml::XMLProfileManager::fillPublisherAttributes(Traits::kProfile, pub, false) !=
          xml::XMLP_ret::XML_OK ||
      xml::XMLProfileManager::fillSubscriberAttributes(Traits::kProfile, sub, false) !=
          xml::XMLP_ret::XML_OK) {
    return Error{std::string("endpoint_discovery: no data_writer and data_reader profiles '") +
                 Traits::kProfile + "' for the static catalogue"};
  }
  const std::string type = typename Traits::PubSub().getName();
  const bool keyed = typename Traits::PubSub().m_isGetKeyDefined;
  auto add = [&](bool writer, const auto& endpoint_qos) {
    const uint16_t slot = detail::endpointSlot(Traits::kTopicSlot, writer);
    const bool reliable =
        endpoint_qos.m_reliability.kind == eprosima::fastrtps::RELIABLE_RELIABILITY_QOS;
    const bool volatile_only =
        endpoint_qos.m_durability.kind == eprosima::fastrtps::VOLATILE_DURABILITY_QOS;
    const auto durability = volatile_only ? detail::StaticDurability::kVolatile
                                          : detail::StaticDurability::kTransientLocal;
    endpoints.push_back({slot, writer, Traits::kTopic, type, keyed, reliable, durability});
  };
  add(true, pub.qos);
  add(false, sub.qos);
  return Status::success();
}

// Switches the participant to STATIC EDP with the run's catalogue (static_discovery.hpp).
Status useStaticEndpointDiscovery(dds::DomainParticipantQos& qos, const ParticipantConfig& config) {
  if (config.participant_count > detail::kStaticMaxParticipants) {
    return Error{"participant_count: static endpoint discovery describes at most " +
                 std::to_string(detail::kStaticMaxParticipants) + " participants"};
  }
  std::vector<detail::StaticEndpoint> endpoints;
  for (Status s : {addStaticEndpoints<protocol::AgentTrajectory>(endpoints),
                   addStaticEndpoints<protocol::ClockTick>(endpoints),
                   addStaticEndpoints<protocol::GroundTruth>(endpoints),
                   addStaticEndpoints<protocol::ObstacleMap>(endpoints),
                   addStaticEndpoints<protocol::Event>(endpoints),
                   addStaticEndpoints<protocol::Command>(endpoints)}) {
    if (!s) {
      return s;
    }
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.use_SIMPLE_EndpointDiscoveryProtocol = false;
  discovery.use_STATIC_EndpointDiscoveryProtocol = true;
  std::error_code no_tmp;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(no_tmp);
  if (no_tmp) {
    return Error{"endpoint_discovery: no temporary directory for the static catalogue: " +
                 no_tmp.message()};
  }
  const std::string catalogue = detail::staticDiscoveryXml(endpoints, config.participant_count);
  Result<std::string> file = detail::sharedCatalogueFile(catalogue, tmp);
  if (!file) {
    return file.error();
  }
  discovery.static_edp_xml_config(("file://" + *file).c_str());
  // The short property names ("EDS_WA_<id>") keep each endpoint's entry in the announcement small.
  qos.properties().properties().emplace_back("dds.discovery.static_edp.exchange_format",
                                             "v1_Reduced");
  qos.name(detail::staticParticipantName(config.participant_index));
  return Status::success();
}

}  // namespace

const char* toString(EndpointDiscovery discovery) {
  return discovery == EndpointDiscovery::kStatic ? "static" : "simple";
}

std::optional<EndpointDiscovery> endpointDiscoveryFromString(std::string_view name) {
  if (name == "simple") {
    return EndpointDiscovery::kSimple;
  }
  if (name == "static") {
    return EndpointDiscovery::kStatic;
  }
  return std::nullopt;
}

Status checkParticipantConfig(const ParticipantConfig& config) {
  std::ostringstream why;
  if (config.participant_count == 0) {
    return Error{"participant_count: must be at least 1"};
  }
  if (config.participant_index >= config.participant_count) {
    why << "participant_index: " << config.participant_index << " is not below participant_count "
        << config.participant_count;
    return Error{why.str()};
  }
  if (config.agent_count > config.participant_count) {
    why << "agent_count: " << config.agent_count << " exceeds participant_count "
        << config.participant_count;
    return Error{why.str()};
  }
  if (config.name.empty()) {
    return Error{"name: must not be empty"};
  }
  for (const std::string& address : config.hosts) {
    if (!isIpv4(address)) {
      return Error{"hosts: '" + address + "' is not an IPv4 address"};
    }
  }
  if (!config.hosts.empty() && config.participant_count < config.agent_count + 2) {
    why << "hosts: a run across hosts needs the world and the recorder after its "
        << config.agent_count << " agents (participant_count " << config.participant_count << ")";
    return Error{why.str()};
  }
  if (Status s = protocol::checkNetworkEmulation(config.emulation); !s) {
    return Error{"emulation." + s.error().message};
  }
  if (config.security.enabled) {
    return checkSecurityFiles(config.security);
  }
  return Status::success();
}

Result<std::unique_ptr<Participant>> Participant::create(const ParticipantConfig& config) {
  return make(config, config.participant_index);
}

Result<std::unique_ptr<Participant>> Participant::createClaiming(const ParticipantConfig& config,
                                                                 uint32_t claimed_index) {
  return make(config, claimed_index);
}

Result<std::unique_ptr<Participant>> Participant::make(const ParticipantConfig& config,
                                                       uint32_t prefix_index) {
  if (Status s = checkParticipantConfig(config); !s) {
    return s.error();
  }
  if (Status s = loadProfiles(config.profile_file); !s) {
    return s.error();
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(config.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return Error{"participant_profile: no Fast DDS participant profile named '" +
                 config.participant_profile + "'"};
  }
  const uint32_t domain = config.domain_id;
  const frtps::PortParameters& port = qos.wire_protocol().port;
  if (Status s = checkPorts(port, domain, mostSlotsOnOneHost(config)); !s) {
    return s.error();
  }
  auto core = std::make_shared<detail::ParticipantCore>(
      config, config.incarnation != 0 ? config.incarnation : deriveIncarnation(), prefix_index);
  detail::DiscoveryGateParams gates;
  gates.announcement_min_interval = config.gates.announcement_min_interval;
  gates.heartbeat_refresh = config.gates.heartbeat_refresh;
  gates.peer_of_destination = runDestinations(config, port);
  gates.announcement_data_refresh = config.gates.announcement_data_refresh;
  gates.senders = core->senders;
  gates.own_prefix = core->prefix;
  if (gates.any()) {
    core->gates = std::make_shared<detail::DiscoveryGates>(gates);
  }
  if (!config.census_dir.empty()) {
    core->census =
        std::make_shared<detail::RtpsCensus>(config.participant_index, config.census_dir);
  }
  std::string self_address;
  if (Status s = prepareTransports(qos, config, *core, self_address); !s) {
    return s.error();
  }
  qos.name(config.name);
  if (config.security.enabled) {
    addSecurityProperties(qos, config.security);
  }
  if (config.endpoint_discovery == EndpointDiscovery::kStatic) {
    if (Status s = useStaticEndpointDiscovery(qos, config); !s) {
      return s.error();
    }
  }
  const uint32_t meta_port = setIdentityAndPeers(qos, config, core->prefix, self_address);
  core->hub->setMetatrafficPorts({meta_port, port.getMulticastPort(domain)});
  core->ports = port;
  core->participant =
      factory->create_participant(domain, qos, &core->listener, dds::StatusMask::none());
  std::ostringstream where;
  where << "participant " << config.participant_index << " in domain " << domain;
  if (core->participant == nullptr) {
    return Error{where.str() + (config.security.enabled
                                    ? ": Fast DDS could not create it (ports in use by another "
                                      "run, or a security file it refused: check them with "
                                      "openssl smime -verify / openssl verify)"
                                    : ": Fast DDS could not create it (ports in use by another "
                                      "run?)")};
  }
  const auto& actual = core->participant->guid().guidPrefix.value;
  std::copy(std::begin(actual), std::end(actual), core->prefix.begin());
  if (core->gates) core->gates->setOwnPrefix(core->prefix);
  if (config.security.enabled && !protocol::isAuthenticatedPrefix(core->prefix.data())) {
    // Fast DDS 2.9 silently runs a participant unsecured when a plugin name is unknown.
    return Error{where.str() +
                 ": security was asked for but the participant is not secured (its GUID prefix "
                 "was not rewritten by PKI-DH: an unknown plugin name or a Fast DDS built "
                 "without security)"};
  }
  core->publisher = core->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  core->subscriber = core->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (core->publisher == nullptr || core->subscriber == nullptr) {
    return Error{where.str() + ": could not create its publisher or subscriber"};
  }
  return std::unique_ptr<Participant>(new Participant(std::move(core)));
}

Participant::Participant(std::shared_ptr<detail::ParticipantCore> core) : core_(std::move(core)) {}

Participant::~Participant() = default;

WaitResult Participant::waitForData(std::chrono::nanoseconds timeout) {
  dds::ConditionSeq active;
  if (core_->waitset.wait(active, detail::toDuration(timeout)) != ReturnCode_t::RETCODE_OK) {
    return WaitResult::kTimeout;
  }
  return core_->wake_condition.get_trigger_value() ? WaitResult::kWoken : WaitResult::kData;
}

void Participant::wake() { core_->wake_condition.set_trigger_value(true); }

uint32_t Participant::discoveredParticipants() const {
  return static_cast<uint32_t>(core_->listener.alive().size());
}

std::vector<uint32_t> Participant::discoveredIndices() const { return core_->listener.alive(); }

protocol::NetworkCounters Participant::networkCounters() const { return core_->networkCounters(); }

protocol::RejectionCounts Participant::rejections() const { return core_->counts.snapshot(); }

protocol::NetworkStats Participant::networkStats() const { return core_->networkStats(); }

Status Participant::setEmulation(const protocol::NetworkEmulation& emulation) {
  if (Status s = protocol::checkNetworkEmulation(emulation); !s) {
    return Error{"emulation." + s.error().message};
  }
  core_->hub->reset(emulation);
  return Status::success();
}

void Participant::setSimTime(double now) { core_->hub->setSimTime(now); }

void Participant::clockStarted() { core_->hub->clockStarted(); }

const ParticipantConfig& Participant::config() const { return core_->config; }

protocol::GuidPrefix Participant::guidPrefix() const { return core_->prefix; }

ParticipantPorts Participant::portsOf(uint32_t index) const {
  return slotPorts(core_->ports, core_->config.domain_id,
                   hostLayoutOf(core_->config).slotOf(index));
}

}  // namespace flip::transport
