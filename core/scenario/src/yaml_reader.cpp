// Internal: type and range checked reads from yaml-cpp nodes, with problems collected, not thrown.
#include "yaml_reader.hpp"

#include "parse_budget.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace flip::scenario::detail {
namespace {

// True when the override path equals `field` or is a parent of it ("agents" covers "agents.count").
bool covers(const std::string& path, const std::string& field) {
  if (field.size() < path.size() || field.compare(0, path.size(), path) != 0) return false;
  return field.size() == path.size() || field[path.size()] == '.' || field[path.size()] == '[';
}

// Optimal string alignment distance: insertions, deletions, substitutions and adjacent swaps.
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

bool looksNumeric(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// Strict decimal parse of a YAML scalar ("1e-3", "+2", "40"); anything else, including YAML's
// .inf and .nan, is not a usable number here.
std::optional<double> scalarToDouble(const std::string& text) {
  std::string_view view(text);
  if (!view.empty() && view.front() == '+') view.remove_prefix(1);
  if (view.empty()) return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (ec != std::errc() || ptr != view.data() + view.size()) return std::nullopt;
  return value;
}

}  // namespace

Diagnostics::Diagnostics(std::string file_source, std::vector<Override> overrides)
    : file_source_(std::move(file_source)), overrides_(std::move(overrides)) {}

void Diagnostics::add(const std::string& field, const std::string& reason) {
  blame(field, reason, false);
}

void Diagnostics::addUnknownKey(const std::string& field, const std::string& reason) {
  blame(field, reason, true);
}

void Diagnostics::blame(const std::string& field, const std::string& reason, bool created) {
  // The last override that wrote this field (or a parent of it) is the source to blame; an
  // unknown key is also blamed on an override that wrote below it, since the override created it.
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    if (covers(it->path, field) || (created && covers(field, it->path))) {
      addForSource(it->source.empty() ? "--set " + it->argument : it->source, field, reason);
      return;
    }
  }
  addForSource(file_source_, field, reason);
}

void Diagnostics::addForSource(const std::string& source, const std::string& field,
                               const std::string& reason) {
  problems_.push_back(Problem{source, field, reason});
}

std::string NumberRange::describe() const {
  const std::string noun = integer ? "an integer" : "a number";
  const bool has_min = min > -1e299;
  const bool has_max = max < 1e299;
  if (has_min && has_max) {
    return noun + " in " + (min_open ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) +
           (max_open ? ")" : "]");
  }
  if (has_min) return noun + (min_open ? " > " : " >= ") + formatNumber(min);
  if (has_max) return noun + (max_open ? " < " : " <= ") + formatNumber(max);
  return integer ? "an integer" : "a finite number";
}

bool NumberRange::contains(double value) const {
  if (!std::isfinite(value)) return false;
  if (integer && value != std::floor(value)) return false;
  if (min_open ? value <= min : value < min) return false;
  if (max_open ? value >= max : value > max) return false;
  return true;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) {
    return "a sequence of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
  }
  const std::string& text = node.Scalar();
  return looksNumeric(text) ? text : "'" + text + "'";
}

std::string formatNumber(double value) {
  // Whole numbers print as integers ("1000000", not "1e+06"); others as their shortest exact text.
  if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return ec == std::errc() ? std::string(buffer, ptr) : std::string("?");
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& known) {
  // No key is this long: a huge one gets no suggestion rather than a table per character.
  constexpr std::size_t kLongestSuggested = 64;
  if (word.size() > kLongestSuggested) return "";
  std::size_t best = std::numeric_limits<std::size_t>::max();
  const std::string* best_word = nullptr;
  for (const auto& candidate : known) {
    const std::size_t d = editDistance(word, candidate);
    if (d < best) {
      best = d;
      best_word = &candidate;
    }
  }
  const std::size_t allowed = std::max<std::size_t>(1, word.size() / 3);
  if (best_word == nullptr || best > allowed) return "";
  return " (did you mean '" + *best_word + "'?)";
}

std::optional<double> readNumber(const YAML::Node& node, const std::string& field,
                                 const NumberRange& range, Diagnostics& diag) {
  std::optional<double> value;
  if (node.IsScalar()) value = scalarToDouble(node.Scalar());
  if (!value || !range.contains(*value)) {
    diag.add(field, "expected " + range.describe() + ", got " + describe(node));
    return std::nullopt;
  }
  return value;
}

std::optional<Eigen::Vector3d> readVec3(const YAML::Node& node, const std::string& field,
                                        Diagnostics& diag) {
  if (!node.IsSequence() || node.size() != 3) {
    diag.add(field, "expected 3 numbers [x, y, z], got " + describe(node));
    return std::nullopt;
  }
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto value = readNumber(node[i], indexPath(field, i), NumberRange::any(), diag);
    if (!value) return std::nullopt;
    out[static_cast<Eigen::Index>(i)] = *value;
  }
  return out;
}

MapReader::MapReader(const YAML::Node& node, std::string path, Diagnostics& diag)
    : node_(node), path_(std::move(path)), diag_(diag) {
  if (!node_.IsDefined() || node_.IsNull()) return;
  if (!node_.IsMap()) {
    malformed_ = true;
    diag_.add(path_, "expected a map of keys, got " + describe(node_));
    return;
  }
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      diag_.add(path_, "keys must be plain names, got " + describe(entry.first));
      continue;
    }
    if (!seen.insert(entry.first.Scalar()).second) {
      diag_.add(field(entry.first.Scalar()), "duplicate key");
    }
  }
}

bool MapReader::has(const std::string& key) const {
  return present() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node MapReader::take(const std::string& key) {
  known_.push_back(key);
  if (!present()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& self = node_;
  YAML::Node child = self[key];
  if (child.IsDefined() && child.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return child;
}

YAML::Node MapReader::peek(const std::string& key) const {
  if (!has(key)) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& self = node_;
  return self[key];
}

std::string MapReader::field(const std::string& key) const { return joinPath(path_, key); }

void MapReader::number(const std::string& key, double& out, const NumberRange& range) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  if (const auto value = readNumber(node, field(key), range, diag_)) out = *value;
}

void MapReader::integer(const std::string& key, int& out, const NumberRange& range) {
  NumberRange whole = range;
  whole.integer = true;
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  if (const auto value = readNumber(node, field(key), whole, diag_)) out = static_cast<int>(*value);
}

void MapReader::seed(const std::string& key, std::uint64_t& out) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  std::uint64_t value = 0;
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    diag_.add(field(key), "expected an integer in [0, 2^64), got " + describe(node));
    return;
  }
  out = value;
}

void MapReader::boolean(const std::string& key, bool& out) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  if (node.IsScalar()) {
    const std::string& t = node.Scalar();
    if (t == "true" || t == "True" || t == "on" || t == "yes") {
      out = true;
      return;
    }
    if (t == "false" || t == "False" || t == "off" || t == "no") {
      out = false;
      return;
    }
  }
  diag_.add(field(key), "expected true or false, got " + describe(node));
}

void MapReader::text(const std::string& key, std::string& out) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  if (!node.IsScalar() || node.Scalar().empty()) {
    diag_.add(field(key), "expected a non-empty string, got " + describe(node));
    return;
  }
  if (node.Scalar().size() > kMaxTextBytes) {
    diag_.add(field(key), "expected at most " + std::to_string(kMaxTextBytes) +
                              " characters, got " + std::to_string(node.Scalar().size()));
    return;
  }
  out = node.Scalar();
}

void MapReader::vec3(const std::string& key, Eigen::Vector3d& out) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  if (const auto value = readVec3(node, field(key), diag_)) out = *value;
}

void MapReader::interval(const std::string& key, double& lo, double& hi, const NumberRange& range) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return;
  const std::string where = field(key);
  if (!node.IsSequence() || node.size() != 2) {
    diag_.add(where, "expected [min, max], got " + describe(node));
    return;
  }
  const auto a = readNumber(node[0], indexPath(where, 0), range, diag_);
  const auto b = readNumber(node[1], indexPath(where, 1), range, diag_);
  if (!a || !b) return;
  if (*a > *b) {
    diag_.add(where, "min " + formatNumber(*a) + " is greater than max " + formatNumber(*b));
    return;
  }
  lo = *a;
  hi = *b;
}

void MapReader::reportChoice(const YAML::Node& node, const std::string& key,
                             const std::vector<std::string>& choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : (i + 1 == choices.size() ? " or " : ", ")) + choices[i];
  }
  const std::string hint = node.IsScalar() ? didYouMean(node.Scalar(), choices) : "";
  diag_.add(field(key), "expected one of " + list + ", got " + describe(node) + hint);
}

void MapReader::finish() {
  if (!present()) return;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) continue;
    const std::string& key = entry.first.Scalar();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    diag_.addUnknownKey(field(key), "unknown key" + didYouMean(key, known_));
  }
}

std::string joinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string indexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::optional<YAML::Node> parseOneDocument(const std::string& text, const std::string& source,
                                           const std::string& what, Diagnostics& diag) {
  try {
    // Every document is parsed: a second one would otherwise be ignored without a word.
    std::vector<YAML::Node> docs;
    {
      const ParseBudget budget;
      docs = YAML::LoadAll(text);
    }
    if (docs.size() > 1) {
      diag.addForSource(source, "",
                        "the file holds " + std::to_string(docs.size()) +
                            " YAML documents (separated by '---'); " + what + " is one document");
      return std::nullopt;
    }
    return docs.empty() ? YAML::Node(YAML::NodeType::Undefined) : docs.front();
  } catch (const YAML::Exception& e) {
    diag.addForSource(source, "",
                      "line " + std::to_string(e.mark.line + 1) + ", column " +
                          std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const std::bad_alloc&) {
    diag.addForSource(source, "", kParseBudgetMessage);
  }
  return std::nullopt;
}

bool isRunName(const std::string& name) {
  return !name.empty() && name.front() != '.' && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
}

}  // namespace flip::scenario::detail
