// flip_hostile: publishes malformed trajectories (and optionally garbage datagrams) on a run's
// domain, impersonating an agent, so a test can check that receivers drop and count them.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>

#include "flip/transport/participant.hpp"
#include "hostile_samples.hpp"

namespace {

std::atomic<bool> g_stop{false};

struct Options {
  uint32_t domain = 0;
  uint32_t index = 0;        // this tool's participant index (and index + 1 for "notagent")
  uint32_t count = 0;        // participants in the run
  uint32_t agents = 0;       // agents in the run
  uint32_t impersonate = 0;  // agent id the trajectories claim
  double rate_hz = 20.0;     // hostile samples per second
  double duration_s = 5.0;
  double wait_matched_s = 20.0;
  std::string host = "127.0.0.1";  // where the garbage datagrams go
  // The run's protocol (flip::scenario_network::endpointDiscoveryFor): a static run matches only
  // participants that use its catalogue.
  flip::transport::EndpointDiscovery discovery = flip::transport::EndpointDiscovery::kSimple;
  std::vector<flip::tools::HostileKind> kinds;
};

constexpr const char* kUsage =
    "usage: flip_hostile --domain D --index I --count N --agents A [--impersonate K]\n"
    "         [--rate HZ] [--duration S] [--wait-matched S] [--host IP]\n"
    "         [--endpoint-discovery simple|static]\n"
    "         [--kinds nan,size,negdur,time,oversized,key,stale,notagent,garbage]\n"
    "Publishes malformed trajectories as participant I (claiming agent K; I+1 sends 'notagent');\n"
    "prints one JSON line with what it published. Exit 2 on bad arguments, 1 on DDS errors.\n";

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) {
      return false;
    }
    const std::string value = argv[++i];
    if (key == "--domain")
      o.domain = static_cast<uint32_t>(std::stoul(value));
    else if (key == "--index")
      o.index = static_cast<uint32_t>(std::stoul(value));
    else if (key == "--count")
      o.count = static_cast<uint32_t>(std::stoul(value));
    else if (key == "--agents")
      o.agents = static_cast<uint32_t>(std::stoul(value));
    else if (key == "--impersonate")
      o.impersonate = static_cast<uint32_t>(std::stoul(value));
    else if (key == "--rate")
      o.rate_hz = std::stod(value);
    else if (key == "--duration")
      o.duration_s = std::stod(value);
    else if (key == "--wait-matched")
      o.wait_matched_s = std::stod(value);
    else if (key == "--host")
      o.host = value;
    else if (key == "--endpoint-discovery") {
      auto discovery = flip::transport::endpointDiscoveryFromString(value);
      if (!discovery) {
        return false;
      }
      o.discovery = *discovery;
    } else if (key == "--kinds") {
      std::stringstream list(value);
      std::string name;
      while (std::getline(list, name, ',')) {
        auto kind = flip::tools::parseHostileKind(name);
        if (!kind) {
          return false;
        }
        o.kinds.push_back(*kind);
      }
    } else {
      return false;
    }
  }
  if (o.kinds.empty()) {
    for (int k = 0; k < flip::tools::kHostileKindCount; ++k) {
      o.kinds.push_back(static_cast<flip::tools::HostileKind>(k));
    }
  }
  return o.count > 0 && o.rate_hz > 0.0;
}

std::unique_ptr<flip::transport::Participant> participant(const Options& o, uint32_t index,
                                                          int64_t claim) {
  flip::transport::ParticipantConfig c;
  c.domain_id = o.domain;
  c.participant_index = index;
  c.participant_count = o.count;
  c.agent_count = o.agents;
  c.endpoint_discovery = o.discovery;
  c.name = "flip_hostile_" + std::to_string(index);
  auto p = claim >= 0
               ? flip::transport::Participant::createClaiming(c, static_cast<uint32_t>(claim))
               : flip::transport::Participant::create(c);
  if (!p) {
    std::fprintf(stderr, "flip_hostile: %s\n", p.error().message.c_str());
    return nullptr;
  }
  return std::move(p).value();
}

void sendGarbage(const flip::transport::Participant& p, const Options& o, std::mt19937_64& rng) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    return;
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  inet_pton(AF_INET, o.host.c_str(), &to.sin_addr);
  for (uint32_t i = 0; i < o.count; ++i) {
    const flip::transport::ParticipantPorts ports = p.portsOf(i);
    for (uint32_t port : {ports.metatraffic, ports.user_data}) {
      const std::vector<uint8_t> d =
          flip::tools::garbageDatagram(o.impersonate, 16 + rng() % 1400, rng);
      to.sin_port = htons(static_cast<uint16_t>(port));
      sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
    }
  }
  close(fd);
}

}  // namespace

int main(int argc, char** argv) {
  using flip::tools::HostileKind;
  Options o;
  try {
    if (!parse(argc, argv, o)) {
      std::fputs(kUsage, stderr);
      return 2;
    }
  } catch (const std::exception&) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });

  auto impostor = participant(o, o.index, o.impersonate);
  if (!impostor) {
    return 1;
  }
  const bool not_agent =
      std::find(o.kinds.begin(), o.kinds.end(), HostileKind::kNotAnAgent) != o.kinds.end();
  auto outsider = not_agent ? participant(o, o.index + 1, -1) : nullptr;
  auto writer = impostor->createWriter<flip::transport::RawTrajectory>();
  auto clock = impostor->createReader<flip::protocol::ClockTick>();
  auto outsider_writer =
      outsider
          ? outsider->createWriter<flip::transport::RawTrajectory>()
          : flip::Result<std::unique_ptr<flip::transport::Writer<flip::transport::RawTrajectory>>>(
                flip::Error{"unused"});
  if (!writer || !clock || (not_agent && !outsider_writer)) {
    std::fprintf(stderr, "flip_hostile: could not create its writers\n");
    return 1;
  }
  const auto wait_end =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(o.wait_matched_s);
  while (!g_stop && (*writer)->matchedReaders() == 0 &&
         std::chrono::steady_clock::now() < wait_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  double sim_time = 0.0;
  std::vector<flip::protocol::ClockTick> ticks;
  auto refreshClock = [&] {
    ticks.clear();
    (*clock)->take(ticks);
    if (!ticks.empty()) {
      sim_time = ticks.back().sim_time;
    }
  };
  refreshClock();
  // One valid sample parked 10 km away, so that "stale" (sequence 1) has a newer sample before it.
  // Sequence 2, barely more: a world or agent that already heard the real agent drops it as
  // stale, so the impostor never teleports a flying agent (with 1000 it once froze agent 5 in a
  // flight test: the world then refused the real agent's lower sequence numbers).
  flip::transport::RawTrajectory parked = flip::tools::validTrajectory(o.impersonate, 2, sim_time);
  for (int row : {0, 6, 12}) {
    parked.coefficients[row * 3] = 1e4;
  }
  uint64_t errors = (*writer)->publish(parked).ok() ? 0 : 1;

  uint64_t refused_by_type = 0;
  std::mt19937_64 rng(12345);
  std::vector<uint64_t> published(flip::tools::kHostileKindCount, 0);
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.duration_s);
  uint32_t seq = 2000;
  for (size_t n = 0; !g_stop && std::chrono::steady_clock::now() < end; ++n) {
    refreshClock();
    const HostileKind kind = o.kinds[n % o.kinds.size()];
    if (kind == HostileKind::kGarbage) {
      sendGarbage(*impostor, o, rng);
    } else {
      auto& w = kind == HostileKind::kNotAnAgent ? *outsider_writer : *writer;
      const uint32_t agent = kind == HostileKind::kNotAnAgent ? o.index + 1 : o.impersonate;
      const bool sent =
          w->publish(flip::tools::hostileTrajectory(kind, agent, o.agents, ++seq, sim_time)).ok();
      // The IDL bounds a trajectory to 64 pieces: Fast DDS refuses to serialize more, so an
      // oversized sample never leaves a FLIP-typed writer (counted, not an error).
      if (!sent && kind == HostileKind::kOversized) {
        ++refused_by_type;
      } else if (!sent) {
        ++errors;
      }
    }
    ++published[static_cast<size_t>(kind)];
    std::this_thread::sleep_for(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(period));
  }

  std::printf(
      "{\"matched_readers\": %u, \"write_errors\": %lu, \"refused_by_type\": %lu, "
      "\"published\": {",
      (*writer)->matchedReaders(), static_cast<unsigned long>(errors),
      static_cast<unsigned long>(refused_by_type));
  const char* separator = "";
  for (int k = 0; k < flip::tools::kHostileKindCount; ++k) {
    const auto kind = static_cast<HostileKind>(k);
    if (std::find(o.kinds.begin(), o.kinds.end(), kind) != o.kinds.end()) {
      std::printf("%s\"%s\": %lu", separator, flip::tools::toString(kind),
                  static_cast<unsigned long>(published[static_cast<size_t>(k)]));
      separator = ", ";
    }
  }
  std::printf("}}\n");
  return errors == 0 ? 0 : 1;
}
