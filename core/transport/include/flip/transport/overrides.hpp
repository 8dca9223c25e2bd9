// The FLIP_DDS_* switches for DDS experiments, read once by each process's main() and applied to
// the participant it configures, so the library itself never consults the environment:
//   FLIP_DDS_ENDPOINT_DISCOVERY=simple|static   overrides the scenario's endpoint discovery
//   FLIP_DDS_ANNOUNCEMENT_GATE_MS=N             announcement gate interval, 0 = off
//   FLIP_DDS_ANNOUNCEMENT_DATA_REFRESH_MS=N     announcements to peers data flows with, 0 = off
//   FLIP_DDS_HEARTBEAT_GATE_MS=N                heartbeat gate refresh, 0 = off
//   FLIP_DDS_CENSUS=DIR                         write an RTPS census to DIR (docs/dds.md)
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "flip/common/result.hpp"
#include "flip/transport/participant.hpp"

namespace flip::transport {

struct TransportOverrides {
  std::optional<EndpointDiscovery> endpoint_discovery;
  std::optional<std::chrono::milliseconds> announcement_min_interval;
  std::optional<std::chrono::milliseconds> announcement_data_refresh;
  std::optional<std::chrono::milliseconds> heartbeat_refresh;
  std::optional<std::string> census_dir;

  void applyTo(ParticipantConfig& config) const;
};

// Reads the variables through `lookup` (std::getenv by default; tests pass their own). A set but
// malformed value is an error naming the variable ("FLIP_DDS_HEARTBEAT_GATE_MS: expected a whole
// number of milliseconds >= 0, got 'ten'"); an empty one counts as unset.
using EnvironmentLookup = std::function<const char*(const char*)>;
Result<TransportOverrides> overridesFromEnvironment(const EnvironmentLookup& lookup = {});

}  // namespace flip::transport
