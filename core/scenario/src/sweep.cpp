// Sweep files: reading and checking the fields, listing the runs.
#include "flip/scenario/sweep.hpp"

#include "yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

namespace flip::scenario {

namespace {

using detail::Diagnostics;
using detail::MapReader;

constexpr std::size_t kMaxBases = 64;
constexpr std::size_t kMaxAxisValues = 1000;
constexpr std::size_t kMaxSeeds = 1000;
constexpr std::size_t kMaxSlugBytes = 80;
constexpr int kMaxJobs = 64;

// A YAML value as the flow text --set takes.
std::string flowText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

bool fileExists(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

void readBases(MapReader& root, const SweepParseInput& in, SweepSpec& spec) {
  if (!root.has("base")) {
    root.diag().add("base",
                    "required: the scenario file (or a list of them) every cell starts from");
    return;
  }
  const YAML::Node node = root.take("base");
  std::vector<std::pair<std::string, std::string>> given;  // field, text
  if (node.IsScalar()) {
    given.emplace_back("base", node.Scalar());
  } else if (node.IsSequence() && node.size() > 0 && node.size() <= kMaxBases) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string field = "base[" + std::to_string(i) + "]";
      if (!node[i].IsScalar()) {
        root.diag().add(field, "expected a scenario path, got " + detail::describe(node[i]));
        continue;
      }
      given.emplace_back(field, node[i].Scalar());
    }
  } else {
    root.diag().add("base", "expected a scenario path or a list of 1 to " +
                                std::to_string(kMaxBases) + " of them, got " +
                                detail::describe(node));
    return;
  }
  std::set<std::string> labels;
  for (const auto& [field, text] : given) {
    const std::filesystem::path path(text);
    std::filesystem::path found;
    if (path.is_absolute()) {
      if (fileExists(path)) found = path;
    } else if (fileExists(in.sweep_dir / path)) {
      found = in.sweep_dir / path;
    } else if (!in.project_root.empty() && fileExists(in.project_root / path)) {
      found = in.project_root / path;
    }
    if (found.empty()) {
      root.diag().add(field, "no scenario file '" + text + "'" +
                                 (path.is_absolute() ? std::string()
                                                     : " beside the sweep file or in the project"));
      continue;
    }
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::weakly_canonical(found, ec);
    spec.bases.push_back(ec ? found : absolute);
    std::string label = found.stem().string();
    for (int k = 2; !labels.insert(label).second; ++k)
      label = found.stem().string() + "-" + std::to_string(k);
    spec.base_labels.push_back(label);
  }
}

// A map of --set keys to values (`set`, one explicit cell); `seed` is refused (seeds has it).
std::vector<SweepSetting> readSettings(const YAML::Node& node, const std::string& field,
                                       Diagnostics& diag) {
  std::vector<SweepSetting> out;
  if (!node.IsMap()) {
    diag.add(field, "expected a map of scenario keys to values (network.default.loss: 0.3), got " +
                        detail::describe(node));
    return out;
  }
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    const std::string at = field + "." + key;
    if (key.empty()) {
      diag.add(field,
               "expected scenario keys like agents.count, got " + detail::describe(entry.first));
    } else if (key == "seed") {
      diag.add(at, "the seed is set by `seeds`, not per cell");
    } else {
      out.push_back({key, flowText(entry.second), at});
    }
  }
  return out;
}

void readAxes(MapReader& root, SweepSpec& spec) {
  const YAML::Node node = root.take("axes");
  if (!node.IsDefined()) return;
  if (!node.IsMap()) {
    root.diag().add("axes",
                    "expected a map of scenario keys to lists of values "
                    "(network.default.loss: [0, 0.1, 0.3]), got " +
                        detail::describe(node));
    return;
  }
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    const std::string field = "axes." + key;
    if (key.empty()) {
      root.diag().add(
          "axes", "expected scenario keys like agents.count, got " + detail::describe(entry.first));
      continue;
    }
    if (key == "seed") {
      root.diag().add(field, "the seed is set by `seeds`, not by an axis");
      continue;
    }
    const YAML::Node& values = entry.second;
    if (!values.IsSequence() || values.size() == 0 || values.size() > kMaxAxisValues) {
      root.diag().add(field, "expected a list of 1 to " + std::to_string(kMaxAxisValues) +
                                 " values, got " + detail::describe(values));
      continue;
    }
    SweepAxis axis{key, {}};
    std::set<std::string> seen;
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::string text = flowText(values[i]);
      if (!seen.insert(text).second) {
        root.diag().add(field + "[" + std::to_string(i) + "]",
                        "'" + text + "' is listed twice (the cells would repeat)");
      }
      axis.values.push_back(std::move(text));
    }
    spec.axes.push_back(std::move(axis));
  }
}

void readCells(MapReader& root, SweepSpec& spec) {
  const YAML::Node node = root.take("cells");
  if (!node.IsDefined()) return;
  if (!node.IsSequence() || node.size() == 0) {
    root.diag().add("cells",
                    "expected a list of cells, each a map of scenario keys to values, "
                    "got " +
                        detail::describe(node));
    return;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    spec.cells.push_back(readSettings(node[i], "cells[" + std::to_string(i) + "]", root.diag()));
  }
}

void readSeeds(MapReader& root, SweepSpec& spec) {
  if (!root.has("seeds")) {
    root.diag().add("seeds",
                    "required: the list of scenario seeds each cell flies with ([1, 2, 3])");
    return;
  }
  const YAML::Node node = root.take("seeds");
  if (!node.IsSequence() || node.size() == 0 || node.size() > kMaxSeeds) {
    root.diag().add("seeds", "expected a list of 1 to " + std::to_string(kMaxSeeds) +
                                 " seeds, got " + detail::describe(node));
    return;
  }
  std::set<std::uint64_t> seen;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string field = "seeds[" + std::to_string(i) + "]";
    std::uint64_t seed = 0;
    std::size_t used = 0;
    const std::string text = node[i].IsScalar() ? node[i].Scalar() : std::string();
    bool ok = !text.empty() && std::isdigit(static_cast<unsigned char>(text.front()));
    if (ok) {
      try {
        seed = std::stoull(text, &used);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || used != text.size()) {
      root.diag().add(field, "expected an integer in [0, 2^64), got " + detail::describe(node[i]));
    } else if (!seen.insert(seed).second) {
      root.diag().add(field, std::to_string(seed) + " is listed twice (the runs would repeat)");
    } else {
      spec.seeds.push_back(seed);
    }
  }
}

std::size_t gridSize(const SweepSpec& spec) {
  std::size_t cells = spec.cells.empty() ? 1 : spec.cells.size();
  for (const SweepAxis& axis : spec.axes) {
    cells = std::min(cells * axis.values.size(), kMaxSweepRuns + 1);
  }
  return cells;
}

// Letters, digits and . _ = - # only: the runs are directory names.
std::string slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                       c == '=' || c == '-' || c == '#';
    if (plain) {
      out += c;
    } else if (!out.empty() && out.back() != '-') {
      out += '-';
    }
    if (out.size() >= kMaxSlugBytes) break;
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

std::string lastSegment(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// A setting in a run id: "loss=0.3"; a map or list value by its place instead, "map#1" (the value
// at index 1 of its axis; in an explicit cell, the cell's index), which keeps ids short and apart.
std::string idPart(const SweepSetting& s, int cell) {
  const bool compound = !s.value.empty() && (s.value.front() == '{' || s.value.front() == '[');
  if (!compound) return lastSegment(s.key) + "=" + s.value;
  std::string index = std::to_string(cell);
  if (!s.field.empty() && s.field.back() == ']') {
    const std::size_t open = s.field.rfind('[');
    index = s.field.substr(open + 1, s.field.size() - open - 2);
  }
  return lastSegment(s.key) + "#" + index;
}

}  // namespace

std::vector<Override> SweepRun::overrides() const {
  std::vector<Override> out;
  for (const SweepSetting& s : settings) {
    out.push_back({s.key + "=" + s.value, s.key, s.value, s.field});
  }
  out.push_back({"seed=" + std::to_string(seed), "seed", std::to_string(seed), "seeds"});
  return out;
}

SweepParseOutcome parseSweep(const SweepParseInput& in) {
  Diagnostics diag(in.source, {});
  const std::optional<YAML::Node> parsed =
      detail::parseOneDocument(in.text, in.source, "a sweep", diag);
  if (!parsed) return {std::nullopt, diag.take()};
  const YAML::Node& doc = *parsed;
  if (!doc.IsDefined() || doc.IsNull() || !doc.IsMap()) {
    diag.add("", "expected a map with base, axes (or cells) and seeds; see docs/experiments.md");
    return {std::nullopt, diag.take()};
  }
  SweepSpec spec;
  spec.name = in.default_name;
  MapReader root(doc, "", diag);
  root.text("name", spec.name);
  if (!detail::isRunName(spec.name)) {
    diag.add("name",
             "expected letters, digits, '-', '_' or '.' (it names the sweep directory), "
             "got '" +
                 spec.name + "'");
  }
  readBases(root, in, spec);
  readAxes(root, spec);
  readCells(root, spec);
  if (!spec.axes.empty() && !spec.cells.empty()) {
    diag.add("cells", "a sweep has axes (a full grid) or cells (an explicit list), not both");
  }
  if (const YAML::Node set = root.take("set"); set.IsDefined()) {
    spec.set = readSettings(set, "set", diag);
  }
  readSeeds(root, spec);
  if (root.has("timeout_s")) {
    double timeout = 0.0;
    root.number("timeout_s", timeout, detail::NumberRange::upTo(1e6));
    spec.timeout_s = timeout;
  }
  root.integer("jobs", spec.jobs, detail::NumberRange::integers(1, kMaxJobs));
  root.finish();
  if (diag.empty()) {
    const std::size_t runs = gridSize(spec) * spec.bases.size() * spec.seeds.size();
    if (runs > kMaxSweepRuns) {
      diag.add("axes", "the sweep has more than " + std::to_string(kMaxSweepRuns) +
                           " runs (bases x cells x seeds); split it");
    }
  }
  if (!diag.empty()) return {std::nullopt, diag.take()};
  return {std::move(spec), {}};
}

Result<SweepSpec> loadSweep(const std::filesystem::path& file,
                            const std::filesystem::path& project_root) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) return Error{file.string() + ": no such file"};
  if (!std::filesystem::is_regular_file(st)) return Error{file.string() + ": not a regular file"};
  if (std::filesystem::file_size(file, ec) > kMaxScenarioBytes) {
    return Error{file.string() + ": more than " + std::to_string(kMaxScenarioBytes) +
                 " bytes; a sweep file is small"};
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return Error{file.string() + ": cannot read the file"};
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  SweepParseOutcome outcome =
      parseSweep({text.str(), file.string(), (ec ? file : absolute).parent_path(), project_root,
                  file.stem().string()});
  if (outcome.spec) return std::move(*outcome.spec);
  std::string message;
  for (const Problem& p : outcome.problems) {
    if (!message.empty()) message += '\n';
    message += p.toString();
  }
  return Error{message};
}

std::vector<SweepRun> expandSweep(const SweepSpec& spec) {
  // The cells' own settings: the explicit list, or the grid (first axis outermost).
  std::vector<std::vector<SweepSetting>> cells;
  if (!spec.cells.empty()) {
    cells = spec.cells;
  } else {
    cells.emplace_back();
    for (const SweepAxis& axis : spec.axes) {
      std::vector<std::vector<SweepSetting>> grown;
      for (const std::vector<SweepSetting>& cell : cells) {
        for (std::size_t i = 0; i < axis.values.size(); ++i) {
          std::vector<SweepSetting> next = cell;
          next.push_back(
              {axis.key, axis.values[i], "axes." + axis.key + "[" + std::to_string(i) + "]"});
          grown.push_back(std::move(next));
        }
      }
      cells = std::move(grown);
    }
  }
  std::vector<SweepRun> runs;
  const std::size_t total = cells.size() * spec.bases.size();
  const int width = total > 999 ? 5 : 3;
  int index = 0;
  for (std::size_t b = 0; b < spec.bases.size(); ++b) {
    for (const std::vector<SweepSetting>& cell : cells) {
      std::string label = spec.bases.size() > 1 ? "base=" + spec.base_labels[b] : std::string();
      std::string name = spec.bases.size() > 1 ? spec.base_labels[b] : std::string();
      for (const SweepSetting& s : cell) {
        label += (label.empty() ? "" : " ") + lastSegment(s.key) + "=" + s.value;
        name += (name.empty() ? "" : "_") + idPart(s, index);
      }
      std::string number = std::to_string(index);
      number.insert(
          0, static_cast<std::size_t>(std::max(0, width - static_cast<int>(number.size()))), '0');
      const std::string stem = number + (name.empty() ? "" : "-" + slug(name));
      std::vector<SweepSetting> settings = spec.set;
      settings.insert(settings.end(), cell.begin(), cell.end());
      for (std::uint64_t seed : spec.seeds) {
        SweepRun run;
        run.id = stem + "-s" + std::to_string(seed);
        run.cell = index;
        run.label = label.empty() ? "(base)" : label;
        run.base = spec.bases[b];
        run.base_label = spec.base_labels[b];
        run.settings = settings;
        run.seed = seed;
        runs.push_back(std::move(run));
      }
      ++index;
    }
  }
  return runs;
}

}  // namespace flip::scenario
