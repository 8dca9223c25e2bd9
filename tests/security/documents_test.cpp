// The governance and permissions documents: what Fast DDS 2.9.1's parser needs (every element,
// in order) and what each identity may do.
#include "flip/security/documents.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace flip::security {
namespace {

// Positions of `tags` in `text`, each after the previous one; false if one is missing or early.
bool inOrder(const std::string& text, const std::vector<std::string>& tags) {
  size_t at = 0;
  for (const std::string& tag : tags) {
    at = text.find(tag, at);
    if (at == std::string::npos) {
      ADD_FAILURE() << tag << " missing or out of order";
      return false;
    }
  }
  return true;
}

TEST(SecurityDocumentsTest, SubjectsAreTheOpensslFormAndItsRfc2253Reversal) {
  EXPECT_EQ(opensslSubject("flip_agent_7"), "/O=FLIP/CN=flip_agent_7");
  EXPECT_EQ(rfc2253Subject("flip_agent_7"), "CN=flip_agent_7,O=FLIP");
}

TEST(SecurityDocumentsTest, GovernanceHasEveryElementInTheParsersOrder) {
  const std::string g = governanceXml(42);
  EXPECT_TRUE(inOrder(
      g, {"<domain_rule>", "<domains><id>42</id></domains>",
          "<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
          "<discovery_protection_kind>ENCRYPT", "<liveliness_protection_kind>ENCRYPT",
          "<rtps_protection_kind>NONE", "<topic_rule>", "<topic_expression>*",
          "<enable_discovery_protection>true", "<enable_liveliness_protection>true",
          "<enable_read_access_control>true", "<enable_write_access_control>true",
          "<metadata_protection_kind>SIGN", "<data_protection_kind>ENCRYPT", "</domain_rule>"}));
}

TEST(SecurityDocumentsTest, PermissionsGrantExactlyTheTopicsAndDenyTheRest) {
  const Identity agent{"flip_agent_3", {{"rt/flip/trajectory"}, {"rt/flip/clock", "rt/flip/map"}}};
  const std::string p = permissionsXml(agent, 7, {"2026-01-01T00:00:00", "2026-01-08T00:00:00"});
  EXPECT_TRUE(inOrder(
      p,
      {"<grant name=\"flip_agent_3_grant\">", "<subject_name>CN=flip_agent_3,O=FLIP</subject_name>",
       "<not_before>2026-01-01T00:00:00</not_before>", "<not_after>2026-01-08T00:00:00</not_after>",
       "<allow_rule>", "<domains><id>7</id></domains>",
       "<publish><topics><topic>rt/flip/trajectory</topic></topics></publish>",
       "<subscribe><topics><topic>rt/flip/clock</topic><topic>rt/flip/map</topic>", "</allow_rule>",
       "<default>DENY</default>", "</grant>"}));
  EXPECT_EQ(p.find("rt/flip/commands"), std::string::npos);
}

TEST(SecurityDocumentsTest, AReadOnlyIdentityHasNoPublishRuleAndAnEmptyOneOnlyADenyRule) {
  const std::string reader =
      permissionsXml({"flip_recorder", {{}, {"rt/flip/events"}}}, 1, {"a", "b"});
  EXPECT_EQ(reader.find("<publish>"), std::string::npos);
  EXPECT_NE(reader.find("<subscribe><topics><topic>rt/flip/events</topic>"), std::string::npos);
  const std::string nothing = permissionsXml({"flip_tool_0", {}}, 1, {"a", "b"});
  EXPECT_EQ(nothing.find("<allow_rule>"), std::string::npos);
  EXPECT_TRUE(inOrder(nothing, {"<deny_rule>", "<domains>", "<publish>", "<subscribe>",
                                "</deny_rule>", "<default>DENY</default>"}));
}

TEST(SecurityDocumentsTest, ValidityIsLocalTimeAroundNow) {
  setenv("TZ", "UTC", 1);
  tzset();
  const Validity v = validityAround(1767225600, 86400, 7 * 86400);  // 2026-01-01T00:00:00Z
  EXPECT_EQ(v.not_before, "2025-12-31T00:00:00");
  EXPECT_EQ(v.not_after, "2026-01-08T00:00:00");
}

TEST(SecurityDocumentsTest, IdentityNamesAreFileNames) {
  EXPECT_TRUE(isIdentityName("flip_agent_12"));
  EXPECT_TRUE(isIdentityName("flip-tool.0"));
  EXPECT_FALSE(isIdentityName(""));
  EXPECT_FALSE(isIdentityName(".hidden"));
  EXPECT_FALSE(isIdentityName("a/b"));
  EXPECT_FALSE(isIdentityName("CN=x,O=y"));
}

}  // namespace
}  // namespace flip::security
