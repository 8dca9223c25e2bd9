// Hostile trajectory and datagram generators of flip_hostile.
#include "hostile_samples.hpp"

#include <algorithm>
#include <limits>

#include "flip/protocol/run_layout.hpp"
#include "flip/protocol/sender_id.hpp"

namespace flip::tools {
namespace {

constexpr const char* kNames[kHostileKindCount] = {
    "nan", "size", "negdur", "time", "oversized", "key", "stale", "notagent", "garbage"};

}  // namespace

const char* toString(HostileKind kind) { return kNames[static_cast<int>(kind)]; }

std::optional<HostileKind> parseHostileKind(const std::string& name) {
  for (int i = 0; i < kHostileKindCount; ++i) {
    if (name == kNames[i]) {
      return static_cast<HostileKind>(i);
    }
  }
  return std::nullopt;
}

transport::RawTrajectory validTrajectory(uint32_t agent, uint32_t seq, double sim_time) {
  transport::RawTrajectory t;
  t.agent_id = agent;
  t.seq = seq;
  t.stamp = sim_time;
  t.start_time = sim_time + 0.2;
  t.durations = {0.5, 0.5, 0.5};
  t.coefficients.assign(t.durations.size() * 18, 0.0);
  return t;
}

transport::RawTrajectory hostileTrajectory(HostileKind kind, uint32_t agent, uint32_t agent_count,
                                           uint32_t seq, double sim_time) {
  transport::RawTrajectory t = validTrajectory(agent, seq, sim_time);
  switch (kind) {
    case HostileKind::kNaN:
      t.coefficients[7] = std::numeric_limits<double>::quiet_NaN();
      break;
    case HostileKind::kWrongSize:
      t.coefficients.resize(t.durations.size() * 17);
      break;
    case HostileKind::kNegativeDuration:
      t.durations[1] = -0.5;
      break;
    case HostileKind::kAbsurdStart:
      t.start_time = 1e12;
      break;
    case HostileKind::kOversized:
      t.durations.assign(200, 0.1);
      t.coefficients.assign(200 * 18, 0.0);
      break;
    case HostileKind::kWrongKey:
      t.agent_id = agent_count > 1 ? (agent + 1) % agent_count : agent + 1;
      break;
    case HostileKind::kStale:
      t.seq = 1;
      break;
    case HostileKind::kNotAnAgent:
    case HostileKind::kGarbage:
      break;
  }
  return t;
}

std::vector<uint8_t> garbageDatagram(uint32_t claimed_index, size_t size, std::mt19937_64& rng) {
  const uint8_t header[8] = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  const protocol::GuidPrefix prefix = protocol::makeGuidPrefix(claimed_index, 0xBAD);
  std::vector<uint8_t> d(sizeof(header) + prefix.size() + size);
  std::copy(std::begin(header), std::end(header), d.begin());
  std::copy(prefix.begin(), prefix.end(), d.begin() + sizeof(header));
  for (size_t i = sizeof(header) + prefix.size(); i < d.size(); ++i) {
    d[i] = static_cast<uint8_t>(rng());
  }
  return d;
}

}  // namespace flip::tools
