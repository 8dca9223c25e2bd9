// Wire compatibility of the ROS 2 package with the IDL FLIP generates its types from: every .msg
// (and the keyed Trajectory.idl) must list the same fields, in the same order, with the same CDR
// types, or ROS 2 tools would misread FLIP's samples.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Field {
  std::string type;  // canonical CDR type: "double", "uint32", "seq<double>", "double[3]", ...
  std::string name;
  bool operator==(const Field& o) const { return type == o.type && name == o.name; }
};

std::ostream& operator<<(std::ostream& out, const Field& f) {
  return out << f.type << ' ' << f.name;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string canonicalScalar(std::string t) {
  static const std::map<std::string, std::string> alias = {
      {"float64", "double"}, {"float32", "float"}, {"bool", "boolean"}, {"byte", "octet"},
      {"uint8", "octet"},    {"octet", "octet"},   {"int8", "int8"}};
  const size_t colons = t.rfind(':');
  if (colons != std::string::npos) {
    t = t.substr(colons + 1);
  }
  if (!t.empty() && t.back() == '_') {
    t.pop_back();  // flip_msgs::msg::dds_::AgentState_ -> AgentState
  }
  const auto it = alias.find(t);
  return it == alias.end() ? t : it->second;
}

// Members of the first struct in an IDL file.
std::vector<Field> idlFields(const std::string& path) {
  std::string text = read(path);
  text = std::regex_replace(text, std::regex("//[^\n]*"), "");
  const size_t open = text.find('{', text.find("struct "));
  const size_t close = text.find("};", open);
  std::vector<Field> fields;
  // sequence<T>, sequence<T, N> (bounded), string<N> (bounded), or a plain type; [N] arrays.
  const std::regex member(
      R"((?:@key\s+)?(sequence<\s*([\w:]+)\s*(?:,\s*(\d+)\s*)?>|string<\s*(\d+)\s*>|[\w:]+)\s+(\w+)\s*(?:\[(\d+)\])?\s*;)");
  const std::string body = text.substr(open + 1, close - open - 1);
  for (std::sregex_iterator it(body.begin(), body.end(), member), end; it != end; ++it) {
    const std::smatch& m = *it;
    std::ostringstream type;
    if (m[2].matched) {
      type << "seq<" << canonicalScalar(m[2]) << (m[3].matched ? "," + m[3].str() : "") << '>';
    } else if (m[4].matched) {
      type << "string<" << m[4].str() << '>';
    } else {
      type << canonicalScalar(m[1]);
    }
    if (m[6].matched) {
      type << '[' << m[6].str() << ']';
    }
    fields.push_back({type.str(), m[5]});
  }
  return fields;
}

std::vector<Field> msgFields(const std::string& path) {
  std::istringstream text(read(path));
  std::vector<Field> fields;
  // T, T[N], T[] (a sequence), T[<=N] (bounded), string<=N (bounded string).
  const std::regex line(R"(^\s*([\w/]+)(?:<=(\d+))?(\[(<=)?(\d*)\])?\s+(\w+)\s*$)");
  std::string l;
  while (std::getline(text, l)) {
    l = l.substr(0, l.find('#'));
    std::smatch m;
    if (l.find('=') != std::string::npos && l.find("<=") == std::string::npos) {
      continue;  // constants
    }
    if (!std::regex_match(l, m, line)) {
      continue;  // comments and blank lines
    }
    const std::string scalar = m[2].matched ? "string<" + m[2].str() + ">" : canonicalScalar(m[1]);
    std::ostringstream type;
    if (!m[3].matched) {
      type << scalar;
    } else if (m[4].matched) {
      type << "seq<" << scalar << ',' << m[5].str() << '>';
    } else if (m[5].length() > 0) {
      type << scalar << '[' << m[5].str() << ']';
    } else {
      type << "seq<" << scalar << '>';
    }
    fields.push_back({type.str(), m[6]});
  }
  return fields;
}

class Ros2MsgsTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Ros2MsgsTest, MsgListsTheIdlFieldsInOrderWithTheSameTypes) {
  const std::string name = GetParam();
  const auto idl = idlFields(std::string(FLIP_IDL_DIR) + "/flip_msgs/" + name + ".idl");
  const auto msg = msgFields(std::string(FLIP_IDL_DIR) + "/ros2/flip_msgs/msg/" + name + ".msg");
  ASSERT_FALSE(idl.empty());
  EXPECT_EQ(msg, idl);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, Ros2MsgsTest,
                         ::testing::Values("NetworkStats", "Trajectory", "Clock", "AgentState",
                                           "GroundTruth", "ObstacleMap", "Event", "Fault",
                                           "Command"));

TEST(Ros2KeyedTrajectoryTest, KeyedIdlMatchesTheFlipIdl) {
  const auto flip = idlFields(std::string(FLIP_IDL_DIR) + "/flip_msgs/Trajectory.idl");
  const auto keyed =
      idlFields(std::string(FLIP_IDL_DIR) + "/ros2/flip_msgs/keyed/msg/Trajectory.idl");
  ASSERT_EQ(flip.size(), 14u);
  EXPECT_EQ(keyed, flip);
}

}  // namespace
