// The agent process's loop: inputs from DDS, the world's commands into the mission, replanning on
// the sim clock, the fault's motion, publication.
#include "flip/agent/agent_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string_view>
#include <utility>

#include "flip/agent/esdf_cache.hpp"
#include "flip/agent/motion.hpp"
#include "flip/agent/obstacle_field.hpp"
#include "flip/participant_setup/participant_setup.hpp"
#include "flip/planning/prediction.hpp"
#include "flip/protocol/agent_status.hpp"
#include "flip/protocol/host_layout.hpp"
#include "flip/scenario/formation.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/scenario/planner_params.hpp"
#include "flip/transport/endpoint.hpp"

namespace flip::agent {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kHoverDuration = 10.0;     // s, hover trajectories before start and while abnormal
constexpr double kStatusLogPeriodS = 10.0;  // wall s between the progress lines of the log
constexpr double kConflictStepS = 0.05;     // s between the samples of a conflict check
constexpr double kConflictReplanGapS = 0.25;  // s: conflicts replan at most this often

}  // namespace

struct AgentNode::Endpoints {
  std::unique_ptr<transport::Writer<protocol::AgentTrajectory>> trajectory_out;
  std::unique_ptr<transport::Reader<protocol::AgentTrajectory>> trajectories;
  std::unique_ptr<transport::Reader<protocol::ClockTick>> clock;
  std::unique_ptr<transport::Reader<protocol::ObstacleMap>> map;
  std::unique_ptr<transport::Reader<protocol::Command>> commands;
  std::unique_ptr<transport::Reader<protocol::GroundTruth>> ground_truth;  // --rejoin, until used
};

AgentNode::AgentNode(const AgentOptions& options, const scenario::Scenario& scenario,
                     const planning::PlannerParams& params, Mission mission)
    : options_(options),
      agents_(scenario.agents.count),
      params_(params),
      planner_(std::make_unique<planning::Planner>(params, &steadySeconds)),
      mission_(std::move(mission)),
      schedule_(params.replan_period_s,
                scenario.world.clock.lockstep
                    ? 0.0
                    : params.replan_period_s * options.agent_id / scenario.agents.count),
      prestart_(scenario.agents.count),
      repeats_(params.repeat_count, params.repeat_interval_s),
      clock_(
          SimClockFollowerParams{.real_time_factor = scenario.world.clock.real_time_factor,
                                 .sample_interval_s = scenario.world.clock.clockSampleInterval()}),
      created_s_(steadySeconds()),
      lockstep_(scenario.world.clock.lockstep) {}

AgentNode::~AgentNode() = default;

Result<std::unique_ptr<AgentNode>> AgentNode::create(const AgentOptions& options,
                                                     const transport::TransportOverrides& dds) {
  auto loaded = scenario::loadScenario(options.scenario);
  if (!loaded) return loaded.error();
  const scenario::Scenario& sc = *loaded;
  if (options.agent_id >= static_cast<uint32_t>(sc.agents.count)) {
    return Error{"--agent-id " + std::to_string(options.agent_id) + ": not below agents.count " +
                 std::to_string(sc.agents.count)};
  }
  auto desired = scenario::desiredFormation(sc.agents.formation, sc.agents.count);
  if (!desired) return desired.error();
  auto params = scenario::plannerParamsFor(sc);
  if (!params) return params.error();
  params->ofps.ransac.seed = sc.seed * 1000003ULL + options.agent_id;
  params->ofps.validate_trajectories = false;  // the transport validated them

  auto config = participant_setup::participantConfigFor(
      sc, participant_setup::Role::kAgent, options.agent_id, options.domain, options.run_dir);
  if (!config) return config.error();
  if (options.index != config->participant_index) {
    return Error{"--index " + std::to_string(options.index) + ": agent " +
                 std::to_string(options.agent_id) + " is participant " +
                 std::to_string(config->participant_index)};
  }
  dds.applyTo(*config);

  const Eigen::Vector3d start =
      scenario::startPosition(sc.agents, *desired, static_cast<int>(options.agent_id));
  std::unique_ptr<AgentNode> node(new AgentNode(
      options, sc, *params, Mission(options.agent_id, *desired, sc.agents.goal_center)));
  auto participant = transport::Participant::create(*config);
  if (!participant) return participant.error();
  node->participant_ = std::move(*participant);
  const protocol::RunLayout run_layout{static_cast<uint32_t>(sc.agents.count)};
  if (protocol::HostLayout(run_layout, sc.network.hosts).partOf(options.agent_id) != 0) {
    node->part_exit_.emplace();
  }
  node->io_ = std::make_unique<Endpoints>();
  Endpoints& io = *node->io_;
  auto tw = node->participant_->createWriter<protocol::AgentTrajectory>();
  auto tr = node->participant_->createReader<protocol::AgentTrajectory>();
  auto cr = node->participant_->createReader<protocol::ClockTick>();
  auto mr = node->participant_->createReader<protocol::ObstacleMap>();
  auto kr = node->participant_->createReader<protocol::Command>();
  if (!tw) return tw.error();
  if (!tr) return tr.error();
  if (!cr) return cr.error();
  if (!mr) return mr.error();
  if (!kr) return kr.error();
  io.trajectory_out = std::move(*tw);
  io.trajectories = std::move(*tr);
  io.clock = std::move(*cr);
  io.map = std::move(*mr);
  io.commands = std::move(*kr);
  for (const scenario::ProcessFaultSpec& f : sc.process_faults) {
    node->joins_in_flight_ =
        node->joins_in_flight_ || (f.kind == scenario::ProcessFaultKind::kLateJoin &&
                                   f.agent == static_cast<int>(options.agent_id));
  }
  node->joins_in_flight_ = node->joins_in_flight_ || options.rejoin;
  if (options.rejoin) {
    auto gr = node->participant_->createReader<protocol::GroundTruth>();
    if (!gr) return gr.error();
    io.ground_truth = std::move(*gr);
    node->awaiting_body_ = true;
  }
  node->committed_ = hoverTrajectory(start, 0.0, kHoverDuration);
  return node;
}

void AgentNode::log(const std::string& line) const {
  std::printf("[agent %u] %s\n", options_.agent_id, line.c_str());
  std::fflush(stdout);
}

Eigen::Matrix3d AgentNode::stateAt(double t) const {
  return committed_.stateAt(t - committed_.startTime());
}

void AgentNode::onMap(const protocol::ObstacleMap& map) {
  // A restarted world publishes the same map again: the field stands (rebuilding it costs every
  // agent a CPU burst at once).
  const std::size_t digest = std::hash<std::string_view>{}(std::string_view(
      reinterpret_cast<const char*>(map.octomap_binary.data()), map.octomap_binary.size()));
  if (esdf_ && map_digest_ && *map_digest_ == std::make_pair(map.version, digest)) return;
  map_digest_ = std::make_pair(map.version, digest);
  const double t0 = steadySeconds();
  Result<CachedField> field =
      options_.esdf_cache ? cachedObstacleField(map, defaultEsdfCacheDir()) : ownObstacleField(map);
  if (!field) {
    log("map rejected: " + field.error().message);
    return;
  }
  esdf_ = std::move(field->field);
  const bool built_here = field->built_here;
  char buf[160];
  std::snprintf(buf, sizeof buf, "map v%u after %.1f s: ESDF %.1f MiB %s, %.0f ms", map.version,
                t0 - created_s_, esdf_->memoryBytes() / 1048576.0, built_here ? "built" : "shared",
                1e3 * (steadySeconds() - t0));
  log(buf);
}

void AgentNode::takeBodyPosition() {
  std::vector<protocol::GroundTruth> truth;
  if (io_->ground_truth->take(truth) == 0) return;
  for (const protocol::AgentState& a : truth.back().agents) {
    if (a.id != options_.agent_id) continue;
    committed_ = hoverTrajectory(a.position, truth.back().sim_time, kHoverDuration);
    awaiting_body_ = false;
    io_->ground_truth.reset();
    char buf[160];
    std::snprintf(buf, sizeof buf, "restarted: body at (%.2f, %.2f, %.2f) at t = %.2f s",
                  a.position.x(), a.position.y(), a.position.z(), truth.back().sim_time);
    log(buf);
    return;
  }
}

bool AgentNode::joinedFlight() const { return esdf_ && sim_time_ >= join_at_s_; }

void AgentNode::takeInputs() {
  if (awaiting_body_) takeBodyPosition();
  std::vector<protocol::ClockTick> ticks;
  if (io_->clock->take(ticks) > 0) {
    if (joins_in_flight_ && !clock_seen_ && ticks.back().running && !awaiting_body_) {
      // Up during the flight (a late join, or a restart that already has its body): gather the
      // others' broadcasts for one replanning period before the first plan.
      join_at_s_ = ticks.back().sim_time + params_.replan_period_s;
      committed_.setStartTime(ticks.back().sim_time);
      log("joining the flight at t = " + std::to_string(ticks.back().sim_time));
    }
    clock_seen_ = !awaiting_body_;
    if (clock_.extrapolating())
      log("the world's clock is back at t = " + std::to_string(ticks.back().sim_time));
    clock_.onTick(ticks.back().sim_time, ticks.back().running, ticks.back().lockstep,
                  steadySeconds(), ticks.back().rate);
    sim_time_ = clock_.now(steadySeconds());
    clock_running_ = ticks.back().running;
    // A running clock is the start signal too: a lost or missed kStart command must not leave
    // this agent hovering while the others fly.
    if (clock_running_) {
      mission_.start();
      participant_->clockStarted();  // network.impair_from: clock_start
    }
    lockstep_ = ticks.back().lockstep;
    io_->trajectories->setSimTime(sim_time_);
    participant_->setSimTime(sim_time_);  // windowed link rules of the emulated network
  } else if (clock_seen_) {
    // Between the world's samples the clock runs on; without them for long the world may be
    // down (a restart), and the swarm flies on on its own clock.
    const bool was = clock_.extrapolating();
    const double before = sim_time_;
    sim_time_ = clock_.now(steadySeconds());
    if (clock_.extrapolating() && !was) {
      log("no clock tick for 1 s: keeping time from t = " + std::to_string(sim_time_));
    }
    if (sim_time_ != before) {
      io_->trajectories->setSimTime(sim_time_);
      participant_->setSimTime(sim_time_);
    }
  }
  std::vector<protocol::ObstacleMap> maps;
  if (io_->map->take(maps) > 0) onMap(maps.back());
  std::vector<protocol::AgentTrajectory> trajectories;
  io_->trajectories->take(trajectories);
  for (protocol::AgentTrajectory& t : trajectories) {
    if (t.agent_id == options_.agent_id) continue;
    watchForConflict(t.trajectory);
    others_[t.agent_id] = std::move(t);
  }
  if (!logged_all_heard_ && static_cast<int>(others_.size()) + 1 == agents_) {
    logged_all_heard_ = true;  // a start-up milestone (the world waits for every agent's)
    char buf[96];
    std::snprintf(buf, sizeof buf, "holds all %d other agents' trajectories after %.1f s",
                  agents_ - 1, steadySeconds() - created_s_);
    log(buf);
  }
  std::vector<protocol::Command> commands;
  io_->commands->take(commands);
  for (const protocol::Command& c : commands) {
    if (c.seq != 0 && c.seq <= last_command_seq_) continue;  // applied already
    last_command_seq_ = std::max(last_command_seq_, c.seq);
    if (!mission_.apply(c, stateAt(sim_time_).col(0))) continue;
    if (c.kind == protocol::CommandKind::kGoalChange ||
        c.kind == protocol::CommandKind::kFormationChange) {
      progress_.reset();
    }
    if (c.kind == protocol::CommandKind::kFault) {
      log(std::string("fault ") + protocol::toString(c.fault.kind) +
          " at t = " + std::to_string(c.sim_time));
    } else if (c.kind == protocol::CommandKind::kStop) {
      committed_ = hoverTrajectory(stateAt(sim_time_).col(0), sim_time_, kHoverDuration);
      if (part_exit_) part_exit_->stopped(steadySeconds());
    }
  }
}

void AgentNode::publish(double stamp, std::uint8_t status, const planning::PlanDiagnostics* diag) {
  if (!mission_.fault().publishes()) return;
  protocol::AgentTrajectory msg;
  msg.agent_id = options_.agent_id;
  msg.seq = ++seq_;
  msg.stamp = stamp;
  msg.trajectory = committed_;
  msg.planner.status = status;
  msg.planner.neighbours = static_cast<uint32_t>(others_.size());
  if (diag != nullptr) {
    msg.planner.iterations = static_cast<uint32_t>(diag->iterations);
    msg.planner.plan_time_ms = diag->ofps_ms + diag->laplacian_ms + diag->optimize_ms;
    msg.planner.ofps_time_ms = diag->ofps_ms;
    msg.planner.inliers = static_cast<uint32_t>(std::lround(diag->ofps_mean_inliers));
    msg.planner.neighbours = static_cast<uint32_t>(diag->neighbors_usable);
  }
  // Compared with what the others hold of this agent (the last sample sent) before it changes.
  const bool urgent = last_sent_ && mission_.started() &&
                      isUrgentChange(last_sent_->trajectory, msg.trajectory, stamp,
                                     params_.conflict_horizon_s, params_.repeat_deviation_m);
  if (Status st = io_->trajectory_out->publish(msg); !st.ok()) log(st.error().message);
  repeats_.published(stamp, urgent);
  if (urgent) ++counters_.urgent;
  last_sent_ = std::move(msg);
}

void AgentNode::repeatIfDue() {
  if (!last_sent_ || !repeats_.due(sim_time_) || !mission_.fault().publishes()) return;
  // The same sample (same seq): receivers that have it drop the copy.
  if (Status st = io_->trajectory_out->publish(*last_sent_); !st.ok()) log(st.error().message);
  repeats_.repeated(sim_time_);
}

void AgentNode::watchForConflict(const planning::Trajectory& other) {
  // Lockstep runs replan on the grid only (their results must not depend on arrival times).
  if (lockstep_ || params_.conflict_horizon_s <= 0.0 || !clock_running_ || !mission_.started() ||
      mission_.stopped() || !mission_.fault().plans()) {
    return;
  }
  if (planning::firstCloserThan(committed_, other, sim_time_,
                                sim_time_ + params_.conflict_horizon_s, kConflictStepS,
                                2.0 * params_.agent_radius)) {
    schedule_.expedite(sim_time_, kConflictReplanGapS);
    ++counters_.conflicts;
  }
}

void AgentNode::flyFault(double t, double t_start, const Eigen::Matrix3d& state) {
  // Silent and crashed agents keep flying what they fly and say nothing.
  if (auto motion = mission_.fault().motion(state, t_start, kHoverDuration)) {
    committed_ = spliceLead(committed_, t, t_start, *motion);
    publish(t, protocol::toCode(protocol::AgentStatus::kAbnormal), nullptr);
  }
}

void AgentNode::replan(double t) {
  if (mission_.fault().expire(t)) log("fault ended at t = " + std::to_string(t));
  const double lead = lockstep_ ? 0.0 : params_.replan_lead_s;
  const double t_start = t + lead;
  const Eigen::Matrix3d state = stateAt(t_start);
  if (!mission_.fault().plans()) {
    flyFault(t, t_start, state);
    return;
  }
  const Eigen::Matrix3Xd& desired = mission_.desired();
  planning::PlannerInput in;
  in.start_time = t_start;
  in.start_state = state;
  in.goal = mission_.goal();
  in.desired_formation = &desired;
  in.self_slot = static_cast<int>(options_.agent_id);
  in.field = esdf_.get();
  in.committed = &committed_;
  in.detour = progress_.update(t, (stateAt(t).col(0) - in.goal).norm());
  in.neighbors.reserve(others_.size());
  for (const auto& [id, msg] : others_) {
    in.neighbors.push_back({static_cast<int>(id), &msg.trajectory});
  }
  planning::PlannerParams p = params_;
  // The scenario may turn the formation off for everyone; an ignore-formation fault for one.
  p.formation_enabled = params_.formation_enabled && mission_.fault().formationEnabled();
  planner_->setParams(p);
  const double wall0 = steadySeconds();
  planning::PlanResult r = planner_->plan(in);
  const double plan_s = steadySeconds() - wall0;
  ++counters_.plans;
  if (in.detour) ++counters_.detours;
  if (!lockstep_ && plan_s * clock_.rate() > lead) ++counters_.late;
  // A failed plan still yields a fresh, honest broadcast: the stop the agent now flies.
  if (planning::isCommittable(r.status)) {
    committed_ = spliceLead(committed_, t, t_start, r.trajectory);
  }
  if (!planning::isUsable(r.status)) ++counters_.failures;
  if (r.status == planning::PlanStatus::kWithoutFormation) ++counters_.without_formation;
  if (r.status == planning::PlanStatus::kContinuing) ++counters_.continuing;
  publish(t, static_cast<std::uint8_t>(r.status), &r.diagnostics);
}

void AgentNode::waitForStart(double wall_now) {
  // Before the start: hover at the start position and say whether the map is in.
  const std::uint8_t status = protocol::toCode(esdf_ ? protocol::AgentStatus::kReady
                                                     : protocol::AgentStatus::kWaitingForMap);
  const bool complete = esdf_ && static_cast<int>(others_.size()) + 1 == agents_;
  const PreStartState state{status, others_.size(), io_->trajectory_out->matchedReaders(),
                            complete};
  if (!mission_.started() && prestart_.due(state, wall_now)) {
    committed_.setStartTime(std::max(0.0, sim_time_));
    publish(sim_time_, status, nullptr);
  }
}

bool AgentNode::recorderPresent() const {
  const std::vector<uint32_t> peers = participant_->discoveredIndices();
  const uint32_t recorder = protocol::RunLayout{static_cast<uint32_t>(agents_)}.recorderIndex();
  return std::binary_search(peers.begin(), peers.end(), recorder);
}

int AgentNode::run(const std::atomic<bool>& stop) {
  log("up: " + std::to_string(agents_) + " agents, domain " + std::to_string(options_.domain));
  double last_status = steadySeconds();
  while (!stop.load()) {
    io_->clock->wait(std::chrono::milliseconds(20));
    takeInputs();
    if (awaiting_body_) continue;  // a restart publishes nothing before it knows where it is
    const double now = steadySeconds();
    // After the stop the world's clock no longer runs: this check comes first.
    // The recorder is looked for only once the stop came (a discovery query per loop otherwise).
    if (part_exit_ && part_exit_->stopped() && part_exit_->due(now, recorderPresent())) {
      log("the flight is over and the recorder has left: leaving (an agent of another host)");
      break;
    }
    if (!mission_.started() || !clock_running_) {
      waitForStart(now);
      continue;
    }
    if (mission_.stopped()) {
      if (schedule_.due(sim_time_)) {
        schedule_.delay(sim_time_);
        publish(sim_time_, protocol::toCode(protocol::AgentStatus::kStopped), nullptr);
      }
      continue;
    }
    if (!joinedFlight()) continue;
    if (schedule_.due(sim_time_)) {
      replan(sim_time_);
      schedule_.advanceAfter(sim_time_);
    }
    repeatIfDue();
    if (now - last_status > kStatusLogPeriodS) {
      last_status = now;
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "t = %.1f s: %llu plans, %llu stopped, %llu without formation, %llu kept, "
                    "%llu detours, %llu late, %llu urgent, %llu conflicts, %zu neighbours",
                    sim_time_, static_cast<unsigned long long>(counters_.plans),
                    static_cast<unsigned long long>(counters_.failures),
                    static_cast<unsigned long long>(counters_.without_formation),
                    static_cast<unsigned long long>(counters_.continuing),
                    static_cast<unsigned long long>(counters_.detours),
                    static_cast<unsigned long long>(counters_.late),
                    static_cast<unsigned long long>(counters_.urgent),
                    static_cast<unsigned long long>(counters_.conflicts), others_.size());
      log(buf);
    }
  }
  log("stopping: " + std::to_string(counters_.plans) + " plans, " +
      std::to_string(counters_.failures) + " failed, " + std::to_string(counters_.urgent) +
      " urgent, " + std::to_string(counters_.conflicts) + " conflicts");
  return 0;
}

}  // namespace flip::agent
