// flip_launch commands: validation, domain lease, run directory, supervision and the summary.
#include "flip/launch/launcher.hpp"

#include "flip/common/own_executable.hpp"
#include "flip/launch/domain_lease.hpp"
#include "flip/launch/hosts_run.hpp"
#include "flip/launch/shm_cleaner.hpp"
#include "flip/launch/supervisor.hpp"
#include "flip/participant_setup/participant_setup.hpp"
#include "flip/protocol/host_layout.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/scenario/planner_params.hpp"
#include "flip/security/run_pki.hpp"
#include "flip/sim_world/placement_check.hpp"
#include "flip/sim_world/world_map.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <set>
#include <string>

namespace flip::launch {
namespace {

constexpr int kExitFailed = 1;
constexpr int kExitInvalid = 2;
constexpr int kToolSlots = 1;  // participant indices after the recorder (protocol::RunLayout)

std::filesystem::path ownDirectory() {
  const std::filesystem::path self = ownExecutable();
  return self.empty() ? std::filesystem::current_path() : self.parent_path();
}

std::filesystem::path orDefault(const std::filesystem::path& given,
                                const std::filesystem::path& fallback) {
  return given.empty() ? fallback : std::filesystem::absolute(given);
}

Result<scenario::Scenario> loadOptions(const LaunchOptions& o) {
  std::vector<scenario::Override> overrides;
  std::string problems;
  for (const auto& set : o.sets) {
    if (auto parsed = scenario::parseOverride(set)) {
      overrides.push_back(*parsed);
    } else {
      problems += parsed.error().message + "\n";
    }
  }
  if (o.agents) {
    const std::string n = std::to_string(*o.agents);
    overrides.push_back({"agents.count=" + n, "agents.count", n});
  }
  if (o.secure) {
    overrides.push_back({"security=true", "security", "true"});
  }
  if (!o.peers.empty()) {
    std::string list = "[";
    for (const std::string& peer : o.peers) list += (list.size() > 1 ? ", " : "") + peer;
    list += "]";
    overrides.push_back({"--peers " + list, "network.hosts", list});
  }
  auto checked = loadChecked(o.scenario, overrides);
  if (!problems.empty()) return Error{problems + (checked ? "" : checked.error().message)};
  return checked;
}

}  // namespace

Result<scenario::Scenario> loadChecked(const std::filesystem::path& file,
                                       const std::vector<scenario::Override>& overrides) {
  auto loaded = scenario::loadScenario(file, overrides);
  if (!loaded) return Error{loaded.error().message + "\n"};
  // The agents against the map the world will build from the same scenario.
  sim_world::MapParams map_params;
  map_params.serialize = false;
  const Result<sim_world::WorldMap> map = sim_world::buildWorldMap(*loaded, map_params);
  if (!map) return Error{file.string() + ": " + map.error().message + "\n"};
  std::string problems;
  for (const sim_world::PlacementProblem& p : sim_world::checkPlacement(*loaded, *map)) {
    problems += file.string() + ": " + p.field + ": " + p.reason + "\n";
  }
  if (!problems.empty()) return Error{problems};
  return loaded;
}

double planLead(const scenario::Scenario& s) {
  const Result<planning::PlannerParams> planner = scenario::plannerParamsFor(s);
  return planner && !s.world.clock.lockstep ? planner->replan_lead_s : 0.0;
}

namespace {

void cleanShm(const std::set<std::string>& before, std::ostream& out) {
  const ShmCleanReport report = cleanStaleShm(before);
  if (report.removed > 0) {
    out << "removed " << report.removed << " Fast DDS file(s) the run left in /dev/shm\n";
  }
  for (const auto& e : report.errors) out << "flip_launch: cannot remove " << e << "\n";
}

void printSummary(const RunPaths& paths, const RunReport& report, double replan_lead_s,
                  std::ostream& out) {
  char head[160];
  std::snprintf(head, sizeof(head), "run %s: %s after %.1f s (wall)", paths.dir.c_str(),
                toString(report.outcome), report.wall_s);
  out << head << "\n";
  for (const auto& r : report.processes) {
    if (isFailure(r.state)) {
      out << "  " << describeEnd(r) << "; log: " << r.spec.log.string() << "\n";
    }
  }
  if (const auto summary = readJson(paths.summary())) {
    out << summaryTable(*summary) << overloadWarning(*summary, replan_lead_s);
  } else {
    out << "  no summary.json (the recorder did not write one)\n";
  }
}

// A secured run's CA, identities and signed documents in <run>/security (docs/dds.md).
Status prepareSecurity(const RunPaths& paths, const scenario::Scenario& s, uint32_t domain,
                       std::ostream& out) {
  const auto start = std::chrono::steady_clock::now();
  const auto identities = participant_setup::runIdentities(static_cast<uint32_t>(s.agents.count));
  const security::SecurityDir dir = security::SecurityDir::ofRun(paths.dir);
  if (Status made = security::createRunPki(dir, identities, domain); !made) {
    return made;
  }
  char line[200];
  std::snprintf(line, sizeof(line),
                "security: %zu identities, CA and signed permissions in %s (%.1f s)\n",
                identities.size(), dir.path().c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  out << line;
  return Status::success();
}

}  // namespace

ChildBinaries resolveBinaries(const LaunchOptions& o) {
  const std::filesystem::path dir = ownDirectory();
  return {orDefault(o.world_bin, (dir / "../sim_world/flip_world").lexically_normal()),
          orDefault(o.recorder_bin, dir / "flip_recorder"),
          orDefault(o.agent_bin, (dir / "../agent/flip_agent").lexically_normal())};
}

Result<scenario::Scenario> loadForRun(const LaunchOptions& options) { return loadOptions(options); }

int runLauncher(const LaunchOptions& o, std::ostream& out, std::ostream& err) {
  if (o.hosts_file && o.command == Command::kRun) return runAcrossHosts(o, out, err);
  const auto scenario = loadOptions(o);
  if (!scenario) {
    err << scenario.error().message;
    return kExitInvalid;
  }
  const scenario::Scenario& s = *scenario;
  if (o.command == Command::kCheck) {
    out << o.scenario.string() << ": ok (" << s.name << ", " << s.agents.count << " agents, "
        << toString(s.agents.formation.shape) << ", " << s.duration_s << " s)\n";
    return 0;
  }
  const ChildBinaries bins = resolveBinaries(o);
  for (const auto& bin : {bins.world, bins.recorder, bins.agent}) {
    if (access(bin.c_str(), X_OK) != 0) {
      err << "flip_launch: " << bin.string() << " is missing or not executable (./flip build)\n";
      return kExitFailed;
    }
  }
  const int part = o.part ? o.part->first - 1 : 0;
  const protocol::HostLayout hosts(
      protocol::RunLayout{static_cast<uint32_t>(s.agents.count), static_cast<uint32_t>(kToolSlots)},
      s.network.hosts);
  DomainLeaseParams lease_params;
  lease_params.lock_dir = o.lock_dir;
  lease_params.participants = static_cast<int>(hosts.slotsOf(static_cast<uint32_t>(part)));
  auto lease = o.domain ? DomainLease::acquireExactly(lease_params, *o.domain)
                        : DomainLease::acquire(lease_params);
  if (!lease) {
    err << lease.error().message << "\n";
    return kExitFailed;
  }
  const auto paths = createRunDir(
      o.out, part == 0 ? s.name : s.name + "-part" + std::to_string(part + 1), std::time(nullptr));
  if (!paths) {
    err << paths.error().message << "\n";
    return kExitFailed;
  }
  if (const auto written = writeFileAtomically(paths->scenario(), scenario::toYaml(s)); !written) {
    err << written.error().message << "\n";
    return kExitFailed;
  }
  if (s.security) {
    if (Status secured = prepareSecurity(*paths, s, static_cast<uint32_t>(lease->domain()), out);
        !secured) {
      err << "flip_launch: " << secured.error().message << "\n";
      return kExitFailed;
    }
  }
  const std::set<std::string> shm_before = shmSnapshot();

  SupervisorParams params;
  params.paths = *paths;
  params.scenario_name = s.name;
  params.agents = s.agents.count;
  params.domain = lease->domain();
  params.endpoint_discovery = scenario::toString(
      scenario::resolveEndpointDiscovery(s.network.endpoint_discovery, s.agents.count, s.security));
  params.duration_s = s.duration_s;
  params.timeout_s = o.timeout_s.value_or(s.timeout_s);
  params.grace_s = o.grace_s;
  params.quiet = o.quiet;
  params.tty = isatty(STDOUT_FILENO) == 1;
  std::vector<ProcessFault> process_faults;
  for (const scenario::ProcessFaultSpec& f : s.process_faults) {
    process_faults.push_back(
        {f.kind == scenario::ProcessFaultKind::kKill, f.agent, f.at_s, f.until_s});
  }
  for (const scenario::ServiceFaultSpec& f : s.service_faults) {
    process_faults.push_back({true, 0, f.at_s, f.until_s,
                              f.process == scenario::ServiceProcess::kWorld
                                  ? ScheduledProcess::kWorld
                                  : ScheduledProcess::kRecorder});
  }
  params.process_actions = processActions(process_faults);
  params.late_joiners = lateJoiners(process_faults);
  params.real_time_factor = s.world.clock.real_time_factor;
  params.impair_from = scenario::toString(s.network.impair_from);
  params.part = part;
  params.parts = static_cast<int>(hosts.partCount());
  params.first_agent = static_cast<int>(hosts.firstAgent(static_cast<uint32_t>(part)));
  params.part_agents = static_cast<int>(hosts.agentsOf(static_cast<uint32_t>(part)));
  params.stop_on_eof = o.stop_on_eof;
  params.agent_nice = o.agent_nice;
  params.world_bin = bins.world;
  params.recorder_bin = bins.recorder;
  params.agent_bin = bins.agent;
  out << "flip run " << s.name << ": " << s.agents.count << " agents, run directory "
      << paths->dir.string() << "\n";
  if (o.part) {
    out << "part " << o.part->first << "/" << o.part->second << " on " << hosts.hostOf(part)
        << ": agents " << params.first_agent << ".." << params.first_agent + params.part_agents - 1
        << (part == 0 ? ", the world and the recorder" : "") << "\n";
  }
  const RunReport report = supervise(params, out);
  cleanShm(shm_before, out);
  if (part != 0) {
    char line[160];
    std::snprintf(line, sizeof(line), "run %s (part %d/%d): %s after %.1f s (wall)\n",
                  paths->dir.c_str(), part + 1, params.parts, toString(report.outcome),
                  report.wall_s);
    out << line;
    for (const auto& r : report.processes) {
      if (isFailure(r.state)) out << "  " << describeEnd(r) << "; log: " << r.spec.log << "\n";
    }
    return exitCode(report);  // the summary is the first part's
  }
  printSummary(*paths, report, planLead(s), out);
  const int code = exitCode(report);
  if (code == 0 && !std::filesystem::exists(paths->summary())) return kExitFailed;
  return code;
}

}  // namespace flip::launch
