// transport::overridesFromEnvironment: the FLIP_DDS_* switches, parsed and applied, bad values
// named.
#include "flip/transport/overrides.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace flip::transport {
namespace {

EnvironmentLookup env(std::map<std::string, std::string> values) {
  return [values = std::move(values)](const char* name) -> const char* {
    const auto it = values.find(name);
    return it == values.end() ? nullptr : it->second.c_str();
  };
}

TEST(OverridesTest, NothingSetChangesNothing) {
  const auto o = overridesFromEnvironment(env({}));
  ASSERT_TRUE(o.ok()) << o.error().message;
  ParticipantConfig config;
  const ParticipantConfig before = config;
  o->applyTo(config);
  EXPECT_EQ(config.endpoint_discovery, before.endpoint_discovery);
  EXPECT_EQ(config.gates.announcement_min_interval, before.gates.announcement_min_interval);
  EXPECT_EQ(config.gates.announcement_data_refresh, before.gates.announcement_data_refresh);
  EXPECT_EQ(config.gates.heartbeat_refresh, before.gates.heartbeat_refresh);
  EXPECT_TRUE(config.census_dir.empty());
}

TEST(OverridesTest, EverySwitchReachesTheConfig) {
  const auto o = overridesFromEnvironment(env({{"FLIP_DDS_ENDPOINT_DISCOVERY", "static"},
                                               {"FLIP_DDS_ANNOUNCEMENT_GATE_MS", "0"},
                                               {"FLIP_DDS_ANNOUNCEMENT_DATA_REFRESH_MS", "60000"},
                                               {"FLIP_DDS_HEARTBEAT_GATE_MS", "2500"},
                                               {"FLIP_DDS_CENSUS", "/tmp/census"}}));
  ASSERT_TRUE(o.ok()) << o.error().message;
  ParticipantConfig config;
  o->applyTo(config);
  EXPECT_EQ(config.endpoint_discovery, EndpointDiscovery::kStatic);
  EXPECT_EQ(config.gates.announcement_min_interval.count(), 0);
  EXPECT_EQ(config.gates.announcement_data_refresh.count(), 60000);
  EXPECT_EQ(config.gates.heartbeat_refresh.count(), 2500);
  EXPECT_EQ(config.census_dir, "/tmp/census");
}

TEST(OverridesTest, EmptyValuesCountAsUnset) {
  const auto o =
      overridesFromEnvironment(env({{"FLIP_DDS_ENDPOINT_DISCOVERY", ""}, {"FLIP_DDS_CENSUS", ""}}));
  ASSERT_TRUE(o.ok());
  EXPECT_FALSE(o->endpoint_discovery.has_value());
  EXPECT_FALSE(o->census_dir.has_value());
}

TEST(OverridesTest, MalformedValuesAreErrorsNamingTheVariable) {
  const std::pair<const char*, const char*> bad[] = {
      {"FLIP_DDS_ENDPOINT_DISCOVERY", "sedp"},
      {"FLIP_DDS_ANNOUNCEMENT_GATE_MS", "-1"},
      {"FLIP_DDS_ANNOUNCEMENT_DATA_REFRESH_MS", "30 s"},
      {"FLIP_DDS_HEARTBEAT_GATE_MS", "ten"},
      {"FLIP_DDS_HEARTBEAT_GATE_MS", "10ms"},
  };
  for (const auto& [name, value] : bad) {
    const auto o = overridesFromEnvironment(env({{name, value}}));
    ASSERT_FALSE(o.ok()) << name << "=" << value;
    EXPECT_EQ(o.error().message.rfind(name, 0), 0u) << o.error().message;
    EXPECT_NE(o.error().message.find(value), std::string::npos) << o.error().message;
  }
}

}  // namespace
}  // namespace flip::transport
