// Internal: readers for each section of a scenario file, the cross-field checks, and --set.
#pragma once

#include "yaml_reader.hpp"

#include <filesystem>

namespace flip::scenario::detail {

// Each reader fills its part of `scenario` from the root map, leaving defaults where the file is
// silent, and records problems in the root reader's diagnostics.
void readAgents(MapReader& root, AgentsSpec& agents);
void readWorld(MapReader& root, const std::filesystem::path& base_dir, WorldSpec& world);
void readPlanner(MapReader& root, PlannerSpec& planner);
void readNetwork(MapReader& root, NetworkSpec& network);
void readFaults(MapReader& root, std::vector<FaultSpec>& faults,
                std::vector<ProcessFaultSpec>& process_faults,
                std::vector<ServiceFaultSpec>& service_faults);
// Command formations start from `base` (the agents' formation): a command may change only the
// shape.
void readCommands(MapReader& root, const FormationSpec& base, std::vector<CommandSpec>& commands);
void readRecorder(MapReader& root, RecorderSpec& recorder);

// Upper bound on agents.count (the RTPS port plan and the 2-core budget are far below it).
inline constexpr int kMaxAgents = 1000;
// List bounds. Commands: the commands topic keeps the last 64 for agents that join late; faults
// (behaviour and process) and links: far above any experiment, far below what floods the world.
// Strings: kMaxTextBytes (yaml_reader.hpp).
inline constexpr std::size_t kMaxCommands = 48;
inline constexpr std::size_t kMaxFaults = 1024;
inline constexpr std::size_t kMaxLinks = 1024;
inline constexpr std::size_t kMaxPartitions = 64;
inline constexpr std::size_t kMaxHosts = 64;

// A formation map (shape, spacing_m, points) at `path`, starting from `base`.
FormationSpec readFormation(const YAML::Node& node, const std::string& path, Diagnostics& diag,
                            const FormationSpec& base);

// Checks that involve more than one field (ids against the count, goal against start, ...).
void validateAcrossFields(const Scenario& scenario, Diagnostics& diag);

// Writes each override into the document; problems with a path are reported against the argument.
void applyOverrides(YAML::Node& root, const std::vector<Override>& overrides, Diagnostics& diag);

}  // namespace flip::scenario::detail
