// Governance and permissions documents for Fast DDS 2.9.1's Access-Permissions plugin.
#include "flip/security/documents.hpp"

#include <algorithm>
#include <cctype>
#include <ctime>
#include <sstream>

namespace flip::security {
namespace {

constexpr const char* kOrganisation = "FLIP";

std::string domains(uint32_t domain) {
  return "<domains><id>" + std::to_string(domain) + "</id></domains>";
}

// A <publish> or <subscribe> rule; nothing for an empty list (a rule needs a topic).
std::string topicRule(const char* tag, const std::vector<std::string>& topics) {
  if (topics.empty()) {
    return "";
  }
  std::ostringstream out;
  out << "      <" << tag << "><topics>";
  for (const std::string& topic : topics) {
    out << "<topic>" << topic << "</topic>";
  }
  out << "</topics></" << tag << ">\n";
  return out.str();
}

std::string localTime(int64_t unix_s) {
  const auto t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  localtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

}  // namespace

std::string opensslSubject(const std::string& name) {
  return std::string("/O=") + kOrganisation + "/CN=" + name;
}

std::string rfc2253Subject(const std::string& name) { return "CN=" + name + ",O=" + kOrganisation; }

std::string governanceXml(uint32_t domain) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds><domain_access_rules><domain_rule>\n"
      << "  " << domains(domain) << "\n"
      << "  <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "  <enable_join_access_control>true</enable_join_access_control>\n"
      << "  <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      << "  <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      << "  <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      << "  <topic_access_rules><topic_rule>\n"
      << "    <topic_expression>*</topic_expression>\n"
      << "    <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "    <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      << "    <enable_read_access_control>true</enable_read_access_control>\n"
      << "    <enable_write_access_control>true</enable_write_access_control>\n"
      << "    <metadata_protection_kind>SIGN</metadata_protection_kind>\n"
      << "    <data_protection_kind>ENCRYPT</data_protection_kind>\n"
      << "  </topic_rule></topic_access_rules>\n"
      << "</domain_rule></domain_access_rules></dds>\n";
  return out.str();
}

std::string permissionsXml(const Identity& identity, uint32_t domain, const Validity& validity) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds><permissions>\n"
      << "  <grant name=\"" << identity.name << "_grant\">\n"
      << "    <subject_name>" << rfc2253Subject(identity.name) << "</subject_name>\n"
      << "    <validity><not_before>" << validity.not_before << "</not_before><not_after>"
      << validity.not_after << "</not_after></validity>\n";
  if (!identity.grant.publish.empty() || !identity.grant.subscribe.empty()) {
    out << "    <allow_rule>\n"
        << "      " << domains(domain) << "\n"
        << topicRule("publish", identity.grant.publish)
        << topicRule("subscribe", identity.grant.subscribe) << "    </allow_rule>\n";
  } else {
    // A grant needs at least one rule.
    out << "    <deny_rule>\n"
        << "      " << domains(domain) << "\n"
        << topicRule("publish", {"*"}) << topicRule("subscribe", {"*"}) << "    </deny_rule>\n";
  }
  out << "    <default>DENY</default>\n"
      << "  </grant>\n"
      << "</permissions></dds>\n";
  return out.str();
}

Validity validityAround(int64_t now_s, int64_t before_s, int64_t after_s) {
  return {localTime(now_s - before_s), localTime(now_s + after_s)};
}

bool isIdentityName(const std::string& name) {
  return !name.empty() && name.front() != '.' && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

}  // namespace flip::security
