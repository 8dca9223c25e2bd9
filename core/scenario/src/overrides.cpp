// `--set key=value` overrides: parsing the argument and writing the value into the YAML document
// by dotted path (agents.count, network.default.loss, faults[1].at_s) before validation.
#include "parse_budget.hpp"
#include "sections.hpp"

#include <cctype>

namespace flip::scenario {

Result<Override> parseOverride(const std::string& argument) {
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Error{"--set " + argument + ": expected key=value, e.g. agents.count=40"};
  }
  return Override{argument, argument.substr(0, eq), argument.substr(eq + 1)};
}

namespace detail {
namespace {

struct Segment {
  std::string key;
  std::vector<std::size_t> indices;  // "points[2][0]" -> key points, indices {2, 0}
};

constexpr std::size_t kMaxIndexDigits = 9;

// Splits "a.b[2].c" into segments; the error says what is wrong with the path.
std::optional<std::vector<Segment>> splitPath(const std::string& path, std::string& error) {
  std::vector<Segment> segments;
  std::size_t i = 0;
  while (i <= path.size()) {
    Segment segment;
    while (i < path.size() &&
           (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_')) {
      segment.key += path[i++];
    }
    if (segment.key.empty()) {
      error = "expected a dotted path of names like agents.count, got '" + path + "'";
      return std::nullopt;
    }
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string digits = path.substr(i + 1, close == std::string::npos ? 0 : close - i - 1);
      if (close == std::string::npos || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos) {
        error = "expected [index] with a whole number in '" + path + "'";
        return std::nullopt;
      }
      // Longer than any list a scenario may hold (and than an unsigned long can parse).
      if (digits.size() > kMaxIndexDigits) {
        error = "index [" + digits.substr(0, 24) + (digits.size() > 24 ? "..." : "") + "] in '" +
                path.substr(0, 200) + "' is out of range";
        return std::nullopt;
      }
      segment.indices.push_back(std::stoul(digits));
      i = close + 1;
    }
    segments.push_back(segment);
    if (i == path.size()) break;
    if (path[i] != '.') {
      error = "unexpected '" + std::string(1, path[i]) + "' in '" + path + "'";
      return std::nullopt;
    }
    ++i;
  }
  return segments;
}

// Walks (creating missing maps) to the parent of the last step and assigns the value there.
bool assign(YAML::Node& root, const std::vector<Segment>& segments, const YAML::Node& value,
            std::string& error) {
  YAML::Node cur;
  cur.reset(root);
  std::string walked;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Segment& segment = segments[s];
    if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap()) {
      error = "cannot set '" + segment.key + "': " + (walked.empty() ? "the document" : walked) +
              " is " + describe(cur) + ", not a map";
      return false;
    }
    walked = joinPath(walked, segment.key);
    const bool last_key = s + 1 == segments.size() && segment.indices.empty();
    if (last_key) {
      cur[segment.key] = value;
      return true;
    }
    YAML::Node next = cur[segment.key];
    cur.reset(next);
    for (std::size_t k = 0; k < segment.indices.size(); ++k) {
      const std::size_t index = segment.indices[k];
      if (!cur.IsSequence()) {
        error = walked + " is " + describe(cur) + ", not a sequence";
        return false;
      }
      if (index >= cur.size()) {
        error = "index " + std::to_string(index) + " is out of range: " + walked + " has " +
                std::to_string(cur.size()) + " entries";
        return false;
      }
      walked = indexPath(walked, index);
      if (s + 1 == segments.size() && k + 1 == segment.indices.size()) {
        cur[index] = value;
        return true;
      }
      YAML::Node element = cur[index];
      cur.reset(element);
    }
  }
  return true;
}

}  // namespace

void applyOverrides(YAML::Node& root, const std::vector<Override>& overrides, Diagnostics& diag) {
  for (const Override& o : overrides) {
    const std::string source = "--set " + o.argument;
    std::string error;
    const auto segments = splitPath(o.path, error);
    if (!segments) {
      diag.addForSource(source, "", error);
      continue;
    }
    YAML::Node value;
    try {
      const ParseBudget budget;
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      diag.addForSource(source, o.path, "cannot read the value as YAML: " + e.msg);
      continue;
    } catch (const std::bad_alloc&) {
      diag.addForSource(source, o.path, kParseBudgetMessage);
      continue;
    }
    if (value.IsNull()) {
      diag.addForSource(source, o.path, "expected a value after '='");
      continue;
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!assign(root, *segments, value, error)) diag.addForSource(source, o.path, error);
  }
}

}  // namespace detail
}  // namespace flip::scenario
