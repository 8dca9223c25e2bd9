// Parsing of the FLIP_DDS_* experiment switches.
#include "flip/transport/overrides.hpp"

#include <cstdlib>

namespace flip::transport {
namespace {

Result<std::optional<std::chrono::milliseconds>> milliseconds(const char* name, const char* text) {
  if (text == nullptr || *text == '\0') {
    return std::optional<std::chrono::milliseconds>{};
  }
  char* end = nullptr;
  const long long ms = std::strtoll(text, &end, 10);
  if (end == text || *end != '\0' || ms < 0) {
    return Error{std::string(name) + ": expected a whole number of milliseconds >= 0, got '" +
                 text + "'"};
  }
  return std::optional<std::chrono::milliseconds>{std::chrono::milliseconds(ms)};
}

}  // namespace

void TransportOverrides::applyTo(ParticipantConfig& config) const {
  if (endpoint_discovery) {
    config.endpoint_discovery = *endpoint_discovery;
  }
  if (announcement_min_interval) {
    config.gates.announcement_min_interval = *announcement_min_interval;
  }
  if (announcement_data_refresh) {
    config.gates.announcement_data_refresh = *announcement_data_refresh;
  }
  if (heartbeat_refresh) {
    config.gates.heartbeat_refresh = *heartbeat_refresh;
  }
  if (census_dir) {
    config.census_dir = *census_dir;
  }
}

Result<TransportOverrides> overridesFromEnvironment(const EnvironmentLookup& lookup) {
  auto get = [&](const char* name) -> const char* {
    return lookup ? lookup(name) : std::getenv(name);
  };
  TransportOverrides o;
  if (const char* text = get("FLIP_DDS_ENDPOINT_DISCOVERY"); text != nullptr && *text != '\0') {
    o.endpoint_discovery = endpointDiscoveryFromString(text);
    if (!o.endpoint_discovery) {
      return Error{std::string("FLIP_DDS_ENDPOINT_DISCOVERY: expected simple or static, got '") +
                   text + "'"};
    }
  }
  auto announcement =
      milliseconds("FLIP_DDS_ANNOUNCEMENT_GATE_MS", get("FLIP_DDS_ANNOUNCEMENT_GATE_MS"));
  if (!announcement) {
    return announcement.error();
  }
  o.announcement_min_interval = *announcement;
  auto data_refresh = milliseconds("FLIP_DDS_ANNOUNCEMENT_DATA_REFRESH_MS",
                                   get("FLIP_DDS_ANNOUNCEMENT_DATA_REFRESH_MS"));
  if (!data_refresh) {
    return data_refresh.error();
  }
  o.announcement_data_refresh = *data_refresh;
  auto heartbeat = milliseconds("FLIP_DDS_HEARTBEAT_GATE_MS", get("FLIP_DDS_HEARTBEAT_GATE_MS"));
  if (!heartbeat) {
    return heartbeat.error();
  }
  o.heartbeat_refresh = *heartbeat;
  if (const char* dir = get("FLIP_DDS_CENSUS"); dir != nullptr && *dir != '\0') {
    o.census_dir = dir;
  }
  return o;
}

}  // namespace flip::transport
