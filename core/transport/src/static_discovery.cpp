// Writes the STATIC EDP catalogue (Fast DDS's <staticdiscovery> XML) of a FLIP run.
#include "static_discovery.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

namespace flip::transport::detail {

std::string staticParticipantName(uint32_t participant_index) {
  return "flip_participant_" + std::to_string(participant_index);
}

int16_t staticUserId(uint32_t participant_index, uint16_t slot) {
  return static_cast<int16_t>(participant_index * kStaticEndpointSlots + slot + 1);
}

namespace {

void writeEndpoint(std::ostringstream& xml, const StaticEndpoint& e, uint32_t index) {
  const char* tag = e.writer ? "writer" : "reader";
  xml << "<" << tag << "><userId>" << staticUserId(index, e.slot) << "</userId><topicName>"
      << e.topic << "</topicName><topicDataType>" << e.type << "</topicDataType><topicKind>"
      << (e.keyed ? "WITH_KEY" : "NO_KEY") << "</topicKind><reliabilityQos>"
      << (e.reliable ? "RELIABLE_RELIABILITY_QOS" : "BEST_EFFORT_RELIABILITY_QOS")
      << "</reliabilityQos><durabilityQos>"
      << (e.durability == StaticDurability::kTransientLocal ? "TRANSIENT_LOCAL_DURABILITY_QOS"
                                                            : "VOLATILE_DURABILITY_QOS")
      << "</durabilityQos></" << tag << ">";
}

}  // namespace

std::string staticDiscoveryXml(const std::vector<StaticEndpoint>& endpoints,
                               uint32_t participant_count) {
  if (participant_count > kStaticMaxParticipants) {
    throw std::invalid_argument("static discovery: at most " +
                                std::to_string(kStaticMaxParticipants) + " participants");
  }
  std::set<uint16_t> slots;
  for (const StaticEndpoint& e : endpoints) {
    if (e.slot >= kStaticEndpointSlots || !slots.insert(e.slot).second) {
      throw std::invalid_argument("static discovery: slot " + std::to_string(e.slot) +
                                  " out of range or repeated");
    }
  }
  std::ostringstream xml;
  xml << "<staticdiscovery>";
  for (uint32_t i = 0; i < participant_count; ++i) {
    xml << "<participant><name>" << staticParticipantName(i) << "</name>";
    for (const StaticEndpoint& e : endpoints) {
      writeEndpoint(xml, e, i);
    }
    xml << "</participant>";
  }
  xml << "</staticdiscovery>";
  return xml.str();
}

}  // namespace flip::transport::detail
