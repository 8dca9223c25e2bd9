// The agent process's loop: inputs from DDS, replanning on the sim clock, faults, publication.
#include "flip/agent/agent_node.hpp"

#include "flip/agent/motion.hpp"
#include "flip/common/agent_status.hpp"
#include "flip/planning/planner_params.hpp"
#include "flip/scenario/formation.hpp"
#include "flip/scenario/loader.hpp"
#include "flip/scenario_network/network_emulation.hpp"
#include "flip/transport/endpoint.hpp"
#include "flip/world/map_io.hpp"

#include <algorithm>
#include <chrono>
#include <tuple>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <thread>

namespace flip::agent {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kHoverDuration = 10.0;       // s, hover trajectories before start and while abnormal
constexpr double kEsdfResolution = 0.2;       // m (docs/world.md: memory per agent)
// Pre-start hover broadcasts (wall s). Each one is N - 1 deliveries, so while discovery is still
// matching peers a change (status, neighbours held, readers matched) is sent at most every
// N / 30 s (1..4 s: 14 thousand deliveries a second at 120 agents were a fifth of the start-up
// datagrams, docs/dds.md), and an unchanged state every kPreStartRefresh.
constexpr double kPreStartRefresh = 5.0;
double preStartMinGap(int agents) {
  return std::clamp(static_cast<double>(agents) / 30.0, 1.0, 4.0);
}

transport::FaultType toTransport(scenario::FaultType t) {
  switch (t) {
    case scenario::FaultType::kHover: return transport::FaultType::kHover;
    case scenario::FaultType::kDrift: return transport::FaultType::kDrift;
    case scenario::FaultType::kWander: return transport::FaultType::kWander;
    case scenario::FaultType::kIgnoreFormation: return transport::FaultType::kIgnoreFormation;
    case scenario::FaultType::kCrash:
    case scenario::FaultType::kSilent: return transport::FaultType::kHover;  // plus silence
  }
  return transport::FaultType::kNone;
}

}  // namespace

struct AgentNode::Endpoints {
  std::unique_ptr<transport::Writer<transport::AgentTrajectory>> trajectory_out;
  std::unique_ptr<transport::Reader<transport::AgentTrajectory>> trajectories;
  std::unique_ptr<transport::Reader<transport::ClockTick>> clock;
  std::unique_ptr<transport::Reader<transport::ObstacleMap>> map;
  std::unique_ptr<transport::Reader<transport::Command>> commands;
};

AgentNode::~AgentNode() = default;

Result<std::unique_ptr<AgentNode>> AgentNode::create(const AgentOptions& options) {
  std::unique_ptr<AgentNode> node(new AgentNode());
  node->created_s_ = steadySeconds();
  node->options_ = options;
  auto loaded = scenario::loadScenario(options.scenario);
  if (!loaded) return Error{loaded.error().message};
  node->scenario_ = *loaded;
  const scenario::Scenario& sc = node->scenario_;
  node->agents_ = sc.agents.count;
  if (options.agent_id >= static_cast<uint32_t>(node->agents_)) {
    return Error{"--agent-id " + std::to_string(options.agent_id) + ": not below agents.count " +
                 std::to_string(node->agents_)};
  }
  if (sc.planner.method != scenario::PlannerMethod::kFlip) {
    // Refuse rather than silently fly FLIP under another name.
    return Error{"planner.method: only 'flip' is implemented by flip_agent (the Laplacian metric exists in "
                 "core/planning/metrics.hpp, the baseline planner does not yet)"};
  }
  auto desired = scenario::desiredFormation(sc.agents.formation, node->agents_);
  if (!desired) return Error{desired.error().message};
  node->desired_ = *desired;
  node->goal_centre_ = sc.agents.goal_center;

  // Planner parameters: defaults, the scenario's overrides, the agent's collision radius.
  planning::PlannerParams& params = node->params_;
  params.agent_radius = std::max(params.agent_radius, sc.agents.radius_m);
  for (const auto& [name, value] : sc.planner.overrides) {
    if (Status st = planning::setPlannerParam(params, name, value); !st.ok()) return Error{st.error().message};
  }
  if (Status st = planning::validateParams(params); !st.ok()) return Error{st.error().message};
  params.ofps.ransac.seed = sc.seed * 1000003ULL + options.agent_id;
  params.ofps.validate_trajectories = false;  // the transport validated them
  node->planner_ = std::make_unique<planning::Planner>(params, &steadySeconds);
  node->lockstep_ = sc.world.clock.lockstep;
  node->phase_ = node->lockstep_ ? 0.0 : params.replan_period_s * options.agent_id / node->agents_;

  // DDS.
  const transport::RunLayout layout{static_cast<uint32_t>(node->agents_), 1};
  transport::ParticipantConfig cfg;
  cfg.domain_id = options.domain;
  cfg.participant_index = options.index;
  cfg.participant_count = layout.participantCount();
  cfg.agent_count = static_cast<uint32_t>(node->agents_);
  cfg.name = "flip_agent_" + std::to_string(options.agent_id);
  auto emulation = scenario_network::networkEmulationFor(sc);
  if (!emulation) return Error{emulation.error().message};
  cfg.emulation = *emulation;
  cfg.endpoint_discovery = scenario_network::endpointDiscoveryFor(sc);
  auto participant = transport::Participant::create(cfg);
  if (!participant) return Error{participant.error().message};
  node->participant_ = std::move(*participant);
  node->io_ = std::make_unique<Endpoints>();
  Endpoints& io = *node->io_;
  auto tw = node->participant_->createWriter<transport::AgentTrajectory>();
  auto tr = node->participant_->createReader<transport::AgentTrajectory>();
  auto cr = node->participant_->createReader<transport::ClockTick>();
  auto mr = node->participant_->createReader<transport::ObstacleMap>();
  auto kr = node->participant_->createReader<transport::Command>();
  if (!tw) return Error{tw.error().message};
  if (!tr) return Error{tr.error().message};
  if (!cr) return Error{cr.error().message};
  if (!mr) return Error{mr.error().message};
  if (!kr) return Error{kr.error().message};
  io.trajectory_out = std::move(*tw);
  io.trajectories = std::move(*tr);
  io.clock = std::move(*cr);
  io.map = std::move(*mr);
  io.commands = std::move(*kr);

  const Eigen::Vector3d start = scenario::startPosition(sc.agents, node->desired_, static_cast<int>(options.agent_id));
  node->committed_ = hoverTrajectory(start, 0.0, kHoverDuration);
  return node;
}

void AgentNode::log(const std::string& line) const {
  std::printf("[agent %u] %s\n", options_.agent_id, line.c_str());
  std::fflush(stdout);
}

Eigen::Matrix3d AgentNode::stateAt(double t) const { return committed_.stateAt(t - committed_.startTime()); }

void AgentNode::buildMap(const transport::ObstacleMap& map) {
  auto tree = world::deserializeOctree(
      std::string_view(reinterpret_cast<const char*>(map.octomap_binary.data()), map.octomap_binary.size()),
      "rt/flip/map");
  if (!tree) {
    log("map rejected: " + tree.error().message);
    return;
  }
  world::EsdfParams p;
  // Grid corners on multiples of the cell size, covering the map bounds plus a margin.
  auto down = [](double v) { return std::floor(v / kEsdfResolution) * kEsdfResolution; };
  auto up = [](double v) { return std::ceil(v / kEsdfResolution) * kEsdfResolution; };
  p.bounds = world::Aabb{Eigen::Vector3d(down(map.bounds_min.x() - 4.0), down(map.bounds_min.y() - 4.0), 0.0),
                         Eigen::Vector3d(up(map.bounds_max.x() + 4.0), up(map.bounds_max.y() + 4.0),
                                         up(std::max(map.bounds_max.z(), 1.0)))};
  p.resolution_m = kEsdfResolution;
  p.floor_enabled = true;
  p.floor_z_m = 0.0;
  p.ceiling_enabled = true;
  p.ceiling_z_m = p.bounds.max.z();
  const double t0 = steadySeconds();
  world::EsdfBuild built = world::EsdfMap::build(**tree, p);
  if (built.map == nullptr) {
    log(std::string("ESDF not built: ") + world::toString(built.status));
    return;
  }
  esdf_ = std::move(built.map);
  char buf[160];
  std::snprintf(buf, sizeof buf, "map v%u after %.1f s: ESDF %.1f MiB, %.0f ms", map.version,
                t0 - created_s_, esdf_->memoryBytes() / 1048576.0, 1e3 * (steadySeconds() - t0));
  log(buf);
}

void AgentNode::handleCommand(const transport::Command& c) {
  if (c.target != transport::kNoAgent && c.target != options_.agent_id) return;
  switch (c.kind) {
    case transport::CommandKind::kStart:
      started_ = true;
      break;
    case transport::CommandKind::kGoalChange:
      goal_centre_ = c.goal;
      break;
    case transport::CommandKind::kFormationChange:
      if (static_cast<int>(c.formation.size()) == agents_) {
        for (int i = 0; i < agents_; ++i) desired_.col(i) = c.formation[static_cast<size_t>(i)];
      }
      break;
    case transport::CommandKind::kFault:
      fault_ = c.fault_type;
      fault_until_ = c.fault_duration > 0.0 ? c.sim_time + c.fault_duration : 0.0;
      fault_params_ = c.fault_params;
      fault_origin_ = stateAt(sim_time_).col(0);
      break;
    case transport::CommandKind::kStop:
      stopped_ = true;
      committed_ = hoverTrajectory(stateAt(sim_time_).col(0), sim_time_, kHoverDuration);
      break;
  }
}

void AgentNode::takeInputs() {
  std::vector<transport::ClockTick> ticks;
  if (io_->clock->take(ticks) > 0) {
    sim_time_ = ticks.back().sim_time;
    clock_running_ = ticks.back().running;
    // A running clock is the start signal too: a lost or missed kStart command must not leave
    // this agent hovering while the others fly.
    if (clock_running_) started_ = true;
    lockstep_ = ticks.back().lockstep;
    io_->trajectories->setSimTime(sim_time_);
  }
  std::vector<transport::ObstacleMap> maps;
  if (io_->map->take(maps) > 0) buildMap(maps.back());
  std::vector<transport::AgentTrajectory> trajectories;
  io_->trajectories->take(trajectories);
  for (transport::AgentTrajectory& t : trajectories) {
    if (t.agent_id != options_.agent_id) others_[t.agent_id] = std::move(t);
  }
  if (!logged_all_heard_ && static_cast<int>(others_.size()) + 1 == agents_) {
    logged_all_heard_ = true;  // a start-up milestone (the world waits for every agent's)
    char buf[96];
    std::snprintf(buf, sizeof buf, "holds all %d other agents' trajectories after %.1f s",
                  agents_ - 1, steadySeconds() - created_s_);
    log(buf);
  }
  std::vector<transport::Command> commands;
  io_->commands->take(commands);
  for (const transport::Command& c : commands) handleCommand(c);
}

void AgentNode::publish(double stamp, std::uint8_t status, const planning::PlanDiagnostics* diag) {
  if (fault_silent_) return;
  transport::AgentTrajectory msg;
  msg.agent_id = options_.agent_id;
  msg.seq = ++seq_;
  msg.stamp = stamp;
  msg.trajectory = committed_;
  msg.planner.status = status;
  msg.planner.neighbours = static_cast<uint32_t>(others_.size());
  if (diag != nullptr) {
    msg.planner.iterations = static_cast<uint32_t>(diag->iterations);
    msg.planner.plan_time_ms = diag->ofps_ms + diag->optimize_ms;
    msg.planner.ofps_time_ms = diag->ofps_ms;
    msg.planner.inliers = static_cast<uint32_t>(std::lround(diag->ofps_mean_inliers));
    msg.planner.neighbours = static_cast<uint32_t>(diag->neighbors_usable);
  }
  if (Status st = io_->trajectory_out->publish(msg); !st.ok()) log(st.error().message);
}

void AgentNode::replan(double t) {
  // Scheduled faults from the scenario (the world flags them; this agent just misbehaves).
  for (const scenario::FaultSpec& f : scenario_.faults) {
    if (f.agent != static_cast<int>(options_.agent_id) || t < f.at_s || (f.until_s && t >= *f.until_s)) continue;
    if (fault_ == transport::FaultType::kNone) {
      fault_ = toTransport(f.type);
      fault_until_ = f.until_s.value_or(0.0);
      fault_origin_ = stateAt(t).col(0);
      fault_params_ = {f.drift_velocity_mps.x(), f.drift_velocity_mps.y(), f.drift_velocity_mps.z(),
                       f.wander_speed_mps, f.wander_radius_m};
      fault_silent_ = f.type == scenario::FaultType::kSilent || f.type == scenario::FaultType::kCrash;
      fault_crash_ = f.type == scenario::FaultType::kCrash;
      log(std::string("fault ") + scenario::toString(f.type) + " at t = " + std::to_string(t));
    }
  }
  if (fault_ != transport::FaultType::kNone && fault_until_ > 0.0 && t >= fault_until_) {
    log("fault ended at t = " + std::to_string(t));
    fault_ = transport::FaultType::kNone;
    fault_silent_ = fault_crash_ = false;
  }
  const double lead = lockstep_ ? 0.0 : params_.replan_lead_s;
  const double t_start = t + lead;
  const Eigen::Matrix3d state = stateAt(t_start);

  if (fault_crash_) return;  // no more plans, no more broadcasts
  if (fault_ != transport::FaultType::kNone && fault_ != transport::FaultType::kIgnoreFormation) {
    if (fault_silent_) return;  // keeps flying its last trajectory, says nothing
    planning::Trajectory abnormal;
    if (fault_ == transport::FaultType::kDrift && fault_params_.size() >= 3) {
      abnormal = driftTrajectory(state.col(0), Eigen::Vector3d(fault_params_[0], fault_params_[1], fault_params_[2]),
                                 t_start, kHoverDuration);
    } else if (fault_ == transport::FaultType::kWander && fault_params_.size() >= 5) {
      const Eigen::Vector3d target = wanderTarget(fault_origin_, fault_params_[4], scenario_.seed + options_.agent_id,
                                                  wander_step_++);
      abnormal = restToRestTrajectory(state, target, fault_params_[3], t_start, kHoverDuration);
    } else {
      abnormal = hoverTrajectory(state.col(0), t_start, kHoverDuration);
    }
    committed_ = spliceLead(committed_, t, t_start, abnormal);
    publish(t, toCode(AgentStatus::kAbnormal), nullptr);
    return;
  }

  planning::PlannerInput in;
  in.start_time = t_start;
  in.start_state = state;
  in.goal = scenario::goalPosition(goal_centre_, desired_, static_cast<int>(options_.agent_id));
  in.desired_formation = &desired_;
  in.self_slot = static_cast<int>(options_.agent_id);
  in.field = esdf_.get();
  in.neighbors.reserve(others_.size());
  for (const auto& [id, msg] : others_) in.neighbors.push_back({static_cast<int>(id), &msg.trajectory});
  planning::PlannerParams p = params_;
  p.formation_enabled = fault_ != transport::FaultType::kIgnoreFormation;
  planner_->setParams(p);
  const double wall0 = steadySeconds();
  planning::PlanResult r = planner_->plan(in);
  const double plan_s = steadySeconds() - wall0;
  ++plans_;
  if (!lockstep_ && plan_s * scenario_.world.clock.real_time_factor > lead) ++late_plans_;
  if (planning::isUsable(r.status)) {
    committed_ = spliceLead(committed_, t, t_start, r.trajectory);
  } else {
    ++plan_failures_;  // keep flying the last valid trajectory; republish it below
  }
  publish(t, static_cast<std::uint8_t>(r.status), &r.diagnostics);
}

int AgentNode::run(const std::atomic<bool>& stop) {
  log("up: " + std::to_string(agents_) + " agents, domain " + std::to_string(options_.domain));
  double last_broadcast = -1e9, last_status = steadySeconds();
  // What the last pre-start broadcast told the others: status, neighbours held, readers matched.
  std::tuple<std::uint8_t, std::size_t, uint32_t> told{0xff, 0, 0};
  while (!stop.load()) {
    io_->clock->wait(std::chrono::milliseconds(20));
    takeInputs();
    const double now = steadySeconds();
    if (!started_ || !clock_running_) {
      // Before the start: hover at the start position and say whether the map is in.
      const std::uint8_t status = toCode(esdf_ ? AgentStatus::kReady : AgentStatus::kWaitingForMap);
      const std::tuple<std::uint8_t, std::size_t, uint32_t> state{
          status, others_.size(), io_->trajectory_out->matchedReaders()};
      const double since = now - last_broadcast;
      if (!started_ && (since >= kPreStartRefresh ||
                        (state != told && since >= preStartMinGap(agents_)))) {
        last_broadcast = now;
        told = state;
        committed_.setStartTime(std::max(0.0, sim_time_));
        publish(sim_time_, status, nullptr);
      }
      continue;
    }
    if (stopped_) {
      if (sim_time_ >= next_replan_) {
        next_replan_ = sim_time_ + params_.replan_period_s;
        publish(sim_time_, toCode(AgentStatus::kStopped), nullptr);
      }
      continue;
    }
    if (sim_time_ + 1e-9 >= next_replan_) {
      replan(sim_time_);
      // Next instant on the schedule k * P + phase strictly after now (a slow cycle skips ahead).
      const double P = params_.replan_period_s;
      next_replan_ = (std::floor((sim_time_ - phase_) / P) + 1.0) * P + phase_;
    }
    if (now - last_status > 10.0) {
      last_status = now;
      char buf[200];
      std::snprintf(buf, sizeof buf, "t = %.1f s: %llu plans, %llu failed, %llu late, %zu neighbours", sim_time_,
                    static_cast<unsigned long long>(plans_), static_cast<unsigned long long>(plan_failures_),
                    static_cast<unsigned long long>(late_plans_), others_.size());
      log(buf);
    }
  }
  log("stopping: " + std::to_string(plans_) + " plans, " + std::to_string(plan_failures_) + " failed");
  return 0;
}

}  // namespace flip::agent
