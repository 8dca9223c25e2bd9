// Scenario loading: read the file, apply --set overrides, read every section, check across fields,
// and report all problems at once.
#include "sections.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace flip::scenario {

std::string Problem::toString() const {
  return field.empty() ? source + ": " + reason : source + ": " + field + ": " + reason;
}

namespace detail {
namespace {

void readTopLevel(MapReader& root, Scenario& s) {
  root.text("name", s.name);
  if (!isRunName(s.name)) {
    root.diag().add("name",
                    "expected letters, digits, '-', '_' or '.' (it names the run "
                    "directory), got '" +
                        s.name + "'");
  }
  root.seed("seed", s.seed);
  root.number("duration_s", s.duration_s, NumberRange::upTo(1e6));
  root.number("timeout_s", s.timeout_s, NumberRange::upTo(1e6));
  root.boolean("security", s.security);
}

}  // namespace
}  // namespace detail

ParseOutcome parseScenario(const ParseInput& input) {
  using detail::applyOverrides;
  using detail::Diagnostics;
  using detail::MapReader;
  using detail::readAgents;
  using detail::readCommands;
  using detail::readFaults;
  using detail::readNetwork;
  using detail::readPlanner;
  using detail::readRecorder;
  using detail::readTopLevel;
  using detail::readWorld;
  using detail::validateAcrossFields;
  Diagnostics diag(input.source, input.overrides);
  const std::optional<YAML::Node> parsed =
      detail::parseOneDocument(input.text, input.source, "a scenario", diag);
  if (!parsed) return {std::nullopt, diag.take()};
  YAML::Node doc = *parsed;
  if (!doc.IsDefined() || doc.IsNull()) {
    diag.addForSource(input.source, "", "the file is empty; see docs/scenario_format.md");
    return {std::nullopt, diag.take()};
  }
  applyOverrides(doc, input.overrides, diag);

  Scenario s;
  s.name = input.default_name;
  MapReader root(doc, "", diag);
  readTopLevel(root, s);
  // Sections without their own seed inherit the scenario seed.
  s.agents.formation.seed = s.seed;
  s.world.map.forest.seed = s.seed;
  s.network.seed = s.seed;
  readAgents(root, s.agents);
  readWorld(root, input.base_dir, s.world);
  readPlanner(root, s.planner);
  readNetwork(root, s.network);
  readFaults(root, s.faults, s.process_faults, s.service_faults);
  readCommands(root, s.agents.formation, s.commands);
  readRecorder(root, s.recorder);
  root.finish();
  // Cross-field checks compare values, so they only run once every field read cleanly; otherwise a
  // default standing in for a bad field would produce misleading follow-up problems.
  if (diag.empty()) validateAcrossFields(s, diag);
  if (!diag.empty()) return {std::nullopt, diag.take()};
  // Sorted through an index (sorting the optionals in place trips GCC 12's -Wmaybe-uninitialized).
  std::vector<std::size_t> order(s.commands.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&s](std::size_t a, std::size_t b) {
    return s.commands[a].at_s < s.commands[b].at_s;
  });
  std::vector<CommandSpec> sorted;
  for (std::size_t i : order) sorted.push_back(s.commands[i]);
  s.commands = std::move(sorted);
  return {std::move(s), {}};
}

namespace {

constexpr const char* kOctomapBinaryHeader = "# Octomap OcTree binary file";

// Why `file` cannot be a scenario or map file (empty when it can): it must be a regular file of at
// most max_bytes. Checked before opening, so a FIFO never blocks the reader.
std::string unreadableReason(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) return "no such file";
  if (!std::filesystem::is_regular_file(st)) return "not a regular file";
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return "cannot read the file (" + ec.message() + ")";
  if (size > max_bytes) {
    return "the file has " + std::to_string(size) + " bytes, more than the " +
           std::to_string(max_bytes) + " a scenario may have";
  }
  return "";
}

// Empty when `file` starts like an OctoMap binary file (.bt, the only kind the world reads), else
// why not. The tree itself is read by the world.
std::string octomapReason(const std::string& file) {
  // Any size: the message bounds what the world may send (ValidationParams::max_map_bytes).
  if (const std::string why = unreadableReason(file, std::numeric_limits<std::uintmax_t>::max());
      !why.empty()) {
    return why + ": " + file;
  }
  std::ifstream in(file, std::ios::binary);
  char head[32] = {};
  in.read(head, sizeof head);
  const std::string first(head, static_cast<std::size_t>(in.gcount()));
  if (!in && in.gcount() == 0) return "cannot read " + file;
  if (first.rfind(kOctomapBinaryHeader, 0) != 0) {
    return std::string("not an OctoMap binary file (.bt: its first line must be '") +
           kOctomapBinaryHeader + "'): " + file;
  }
  return "";
}

}  // namespace

Result<Scenario> loadScenario(const std::filesystem::path& file,
                              const std::vector<Override>& overrides) {
  if (const std::string why = unreadableReason(file, kMaxScenarioBytes); !why.empty()) {
    return Error{file.string() + ": " + why};
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return Error{file.string() + ": cannot read the file (" +
                 std::error_code(errno, std::generic_category()).message() + ")"};
  }
  std::stringstream text;
  text << in.rdbuf();
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  ParseInput input{text.str(), file.string(), (ec ? file : absolute).parent_path(),
                   file.stem().string(), overrides};
  ParseOutcome outcome = parseScenario(input);
  if (outcome.scenario && outcome.scenario->world.map.kind == MapKind::kOctomap) {
    if (const std::string why = octomapReason(outcome.scenario->world.map.octomap_file);
        !why.empty()) {
      detail::Diagnostics diag(input.source, overrides);
      diag.add("world.map.octomap_file", why);
      outcome.problems = diag.take();
    }
  }
  if (outcome.problems.empty()) return std::move(*outcome.scenario);
  std::string message;
  for (const Problem& p : outcome.problems) {
    if (!message.empty()) message += '\n';
    message += p.toString();
  }
  return Error{message};
}

}  // namespace flip::scenario
