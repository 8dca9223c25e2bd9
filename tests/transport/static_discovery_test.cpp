// The STATIC EDP catalogue of a run: every participant with every endpoint slot, user ids unique
// across the catalogue (Fast DDS refuses repeats), accepted by Fast DDS's own checker.
#include "static_discovery.hpp"

#include "catalogue_file.hpp"

#include <gtest/gtest.h>

#include "flip_test/temp_dir.hpp"

#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace flip::transport::detail {
namespace {

std::vector<StaticEndpoint> twoTopics() {
  return {
      {0, true, "rt/flip/trajectory", "flip_msgs::msg::dds_::Trajectory_", true, false,
       StaticDurability::kVolatile},
      {1, false, "rt/flip/trajectory", "flip_msgs::msg::dds_::Trajectory_", true, false,
       StaticDurability::kVolatile},
      {6, true, "rt/flip/map", "flip_msgs::msg::dds_::ObstacleMap_", false, true,
       StaticDurability::kTransientLocal},
  };
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST(StaticDiscoveryTest, ListsEveryEndpointOfEveryParticipantWithUniqueUserIds) {
  const std::string xml = staticDiscoveryXml(twoTopics(), 5);
  EXPECT_EQ(count(xml, "<participant>"), 5u);
  EXPECT_EQ(count(xml, "<writer>"), 10u);
  EXPECT_EQ(count(xml, "<reader>"), 5u);
  for (uint32_t i = 0; i < 5; ++i) {
    EXPECT_NE(xml.find("<name>" + staticParticipantName(i) + "</name>"), std::string::npos) << i;
  }
  std::set<int> ids;
  const std::regex user_id("<userId>([0-9]+)</userId>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), user_id);
       it != std::sregex_iterator(); ++it) {
    EXPECT_TRUE(ids.insert(std::stoi((*it)[1])).second) << "repeated user id " << (*it)[1];
  }
  EXPECT_EQ(ids.size(), 15u);
  EXPECT_GT(*ids.begin(), 0);
  // The map writer of participant 3: slot 6, reliable, transient local, unkeyed.
  const std::string map3 = "<writer><userId>" + std::to_string(staticUserId(3, 6)) +
                           "</userId><topicName>rt/flip/map</topicName>";
  const size_t at = xml.find(map3);
  ASSERT_NE(at, std::string::npos);
  const std::string entry = xml.substr(at, xml.find("</writer>", at) - at);
  EXPECT_NE(entry.find("<topicKind>NO_KEY</topicKind>"), std::string::npos);
  EXPECT_NE(entry.find("RELIABLE_RELIABILITY_QOS"), std::string::npos);
  EXPECT_NE(entry.find("TRANSIENT_LOCAL_DURABILITY_QOS"), std::string::npos);
}

TEST(StaticDiscoveryTest, UserIdsOfDifferentParticipantsNeverCollide) {
  std::set<int> ids;
  for (uint32_t i = 0; i < kStaticMaxParticipants; ++i) {
    for (uint16_t slot = 0; slot < kStaticEndpointSlots; ++slot) {
      const int id = staticUserId(i, slot);
      ASSERT_GT(id, 0);
      ASSERT_TRUE(ids.insert(id).second) << i << " " << slot;
    }
  }
}

TEST(StaticDiscoveryTest, FastDdsAcceptsTheCatalogue) {
  std::string uri = "data://" + staticDiscoveryXml(twoTopics(), 3);
  EXPECT_EQ(
      eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->check_xml_static_discovery(
          uri),
      ReturnCode_t::RETCODE_OK);
  std::string broken = "data://<staticdiscovery><participant>";
  EXPECT_NE(
      eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->check_xml_static_discovery(
          broken),
      ReturnCode_t::RETCODE_OK);
}

TEST(StaticDiscoveryTest, RefusesSlotsOutOfRangeRepeatedSlotsAndTooManyParticipants) {
  std::vector<StaticEndpoint> endpoints = twoTopics();
  endpoints[2].slot = kStaticEndpointSlots;
  EXPECT_THROW(staticDiscoveryXml(endpoints, 2), std::invalid_argument);
  endpoints[2].slot = 1;
  EXPECT_THROW(staticDiscoveryXml(endpoints, 2), std::invalid_argument);
  EXPECT_THROW(staticDiscoveryXml(twoTopics(), kStaticMaxParticipants + 1), std::invalid_argument);
  EXPECT_NO_THROW(staticDiscoveryXml(twoTopics(), 0));
}

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(CatalogueFileTest, WritesOnceReusesAndRepairsAFileOfTheSameName) {
  const flip_test::TempDir temp("catalogue");
  const std::filesystem::path& dir = temp.path();
  const std::string xml = staticDiscoveryXml(twoTopics(), 4);
  const auto first = sharedCatalogueFile(xml, dir);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(contents(*first), xml);
  const auto again = sharedCatalogueFile(xml, dir);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *first);
  // Same size, other bytes (a planted or damaged file): replaced, never trusted.
  std::string damaged = xml;
  damaged[damaged.size() / 2] ^= 1;
  std::ofstream(*first, std::ios::binary | std::ios::trunc) << damaged;
  const auto repaired = sharedCatalogueFile(xml, dir);
  ASSERT_TRUE(repaired.ok());
  EXPECT_EQ(*repaired, *first);
  EXPECT_EQ(contents(*repaired), xml);
  // Another run's catalogue has another name; no temporary file is left behind.
  const auto other = sharedCatalogueFile(staticDiscoveryXml(twoTopics(), 5), dir);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(*other, *first);
  const std::filesystem::path own = std::filesystem::path(*first).parent_path();
  EXPECT_EQ(own.parent_path(), dir);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(own),
                          std::filesystem::directory_iterator()),
            2);
  EXPECT_EQ(std::filesystem::status(own).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_all);
  EXPECT_FALSE(sharedCatalogueFile(xml, dir / "missing").ok());
}

TEST(CatalogueFileTest, APlantedDirectoryIsNeverWrittenInto) {
  const flip_test::TempDir temp("catalogue_planted");
  const std::string xml = staticDiscoveryXml(twoTopics(), 4);
  const std::filesystem::path elsewhere = temp.path() / "elsewhere";
  std::filesystem::create_directory(elsewhere);
  const std::filesystem::path own = temp.path() / ("flip-" + std::to_string(geteuid()));
  std::filesystem::create_directory_symlink(elsewhere, own);  // a symlink in its place
  const auto via_link = sharedCatalogueFile(xml, temp.path());
  ASSERT_FALSE(via_link.ok());
  EXPECT_NE(via_link.error().message.find("not a private directory"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(elsewhere));
  std::filesystem::remove(own);
  std::filesystem::create_directory(own);
  std::filesystem::permissions(own, std::filesystem::perms::all);  // open to everyone
  EXPECT_FALSE(sharedCatalogueFile(xml, temp.path()).ok());
  std::filesystem::permissions(own, std::filesystem::perms::owner_all);
  EXPECT_TRUE(sharedCatalogueFile(xml, temp.path()).ok());
}

}  // namespace
}  // namespace flip::transport::detail
