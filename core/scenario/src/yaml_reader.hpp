// Internal: a schema-checking reader over yaml-cpp nodes. Each read checks type and range, records
// a problem instead of throwing, and MapReader::finish() reports keys nobody asked for.
#pragma once

#include "flip/scenario/loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace flip::scenario::detail {

// Collects problems; attributes each one to the --set argument that wrote the field, if any.
class Diagnostics {
 public:
  Diagnostics(std::string file_source, std::vector<Override> overrides);

  void add(const std::string& field, const std::string& reason);
  // As add(), for a key that should not exist: blamed on a --set that wrote at or below it.
  void addUnknownKey(const std::string& field, const std::string& reason);
  void addForSource(const std::string& source, const std::string& field, const std::string& reason);
  bool empty() const { return problems_.empty(); }
  std::vector<Problem> take() { return std::move(problems_); }

 private:
  void blame(const std::string& field, const std::string& reason, bool created);

  std::string file_source_;
  std::vector<Override> overrides_;
  std::vector<Problem> problems_;
};

// Allowed interval of a number; describe() gives the words used in messages ("a number > 0").
struct NumberRange {
  double min = -1e300;
  double max = 1e300;
  bool min_open = false;  // true: min itself is excluded
  bool max_open = false;
  bool integer = false;  // whole numbers only
  std::string describe() const;
  bool contains(double value) const;

  static NumberRange any() { return {}; }
  static NumberRange positive() { return {0.0, 1e300, true, false, false}; }
  static NumberRange nonNegative() { return {0.0, 1e300, false, false, false}; }
  static NumberRange unit() { return {0.0, 1.0, false, false, false}; }
  static NumberRange between(double lo, double hi) { return {lo, hi, false, false, false}; }
  static NumberRange upTo(double hi) { return {0.0, hi, true, false, false}; }  // (0, hi]
  static NumberRange integers(double lo, double hi) { return {lo, hi, false, false, true}; }
};

inline constexpr std::size_t kMaxTextBytes = 4096;  // any string field (name, octomap_file)

// "-3", "'abc'", "a map", "a sequence of 2 items", "nothing".
std::string describe(const YAML::Node& node);
// Shortest text that reads back to the same double.
std::string formatNumber(double value);
// " (did you mean 'count'?)" when one known word is close to `word`, else "".
std::string didYouMean(std::string_view word, const std::vector<std::string>& known);
// A name that can name a directory: letters, digits, '-', '_', '.', not starting with '.'
// (a scenario's run directory, a sweep's directory).
bool isRunName(const std::string& name);

std::optional<double> readNumber(const YAML::Node& node, const std::string& field,
                                 const NumberRange& range, Diagnostics& diag);
std::optional<Eigen::Vector3d> readVec3(const YAML::Node& node, const std::string& field,
                                        Diagnostics& diag);

// The one YAML document of `text`, parsed under the memory budget (parse_budget.hpp); an empty
// text gives an undefined node. Nothing, with the problem added for `source`, when the text does
// not parse, exhausts the budget or holds several documents (`what` names the file's kind in that
// message: "a scenario").
std::optional<YAML::Node> parseOneDocument(const std::string& text, const std::string& source,
                                           const std::string& what, Diagnostics& diag);

// Reads the fields of one YAML map. An absent node is an empty map; a non-map node is a problem.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, Diagnostics& diag);

  bool present() const { return node_.IsDefined() && node_.IsMap(); }
  bool malformed() const { return malformed_; }  // present but not a map (already reported)
  bool has(const std::string& key) const;
  // Marks `key` as known and returns its node (undefined when absent).
  YAML::Node take(const std::string& key);
  // take() without marking `key` as known, to decide how to read an entry.
  YAML::Node peek(const std::string& key) const;
  std::string field(const std::string& key) const;
  Diagnostics& diag() { return diag_; }

  void number(const std::string& key, double& out, const NumberRange& range);
  void integer(const std::string& key, int& out, const NumberRange& range);
  void seed(const std::string& key, std::uint64_t& out);
  void boolean(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);
  void vec3(const std::string& key, Eigen::Vector3d& out);
  // A [min, max] pair with min <= max, both inside `range`.
  void interval(const std::string& key, double& lo, double& hi, const NumberRange& range);
  // Reads a name and maps it through `parse`; `choices` lists the accepted names for messages.
  // True when the key is present and valid.
  template <typename Enum, typename Parse>
  bool choice(const std::string& key, Enum& out, Parse parse,
              const std::vector<std::string>& choices);

  // Reports every key that was never taken, with a did-you-mean against the taken ones.
  void finish();

 private:
  void reportChoice(const YAML::Node& node, const std::string& key,
                    const std::vector<std::string>& choices);

  YAML::Node node_;
  std::string path_;
  Diagnostics& diag_;
  std::vector<std::string> known_;
  bool malformed_ = false;
};

template <typename Enum, typename Parse>
bool MapReader::choice(const std::string& key, Enum& out, Parse parse,
                       const std::vector<std::string>& choices) {
  const YAML::Node node = take(key);
  if (!node.IsDefined()) return false;
  if (node.IsScalar()) {
    if (const auto parsed = parse(node.Scalar())) {
      out = *parsed;
      return true;
    }
  }
  reportChoice(node, key, choices);
  return false;
}

// The names of enum values 0..last, for "expected one of ..." messages.
template <typename Enum>
std::vector<std::string> enumNames(Enum last) {
  std::vector<std::string> names;
  for (int i = 0; i <= static_cast<int>(last); ++i) {
    names.emplace_back(toString(static_cast<Enum>(i)));
  }
  return names;
}

// Child path helpers: "agents" + "count" -> "agents.count"; "faults" + 2 -> "faults[2]".
std::string joinPath(const std::string& parent, const std::string& key);
std::string indexPath(const std::string& parent, std::size_t index);

}  // namespace flip::scenario::detail
