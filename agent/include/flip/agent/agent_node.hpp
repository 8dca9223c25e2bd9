// One FLIP agent as a process: its DDS endpoints, its planner and map, and the replanning loop on
// the world's simulation clock (docs/runtime.md). main.cpp constructs it and calls run().
#pragma once

#include "flip/common/result.hpp"
#include "flip/planning/planner.hpp"
#include "flip/scenario/scenario.hpp"
#include "flip/transport/participant.hpp"
#include "flip/world/esdf.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace flip::agent {

struct AgentOptions {
  std::filesystem::path scenario;  // the run's scenario.yaml
  uint32_t domain = 0;             // DDS domain of the run
  uint32_t index = 0;              // participant index (= agent id)
  uint32_t agent_id = 0;
  std::filesystem::path run_dir;
};

class AgentNode {
 public:
  // Loads the scenario, builds the planner and the DDS participant. Errors name the cause.
  static Result<std::unique_ptr<AgentNode>> create(const AgentOptions& options);
  ~AgentNode();

  // Runs until `stop` becomes true; returns the process exit code (0 = clean stop).
  int run(const std::atomic<bool>& stop);

 private:
  AgentNode() = default;
  struct Endpoints;

  void takeInputs();
  void handleCommand(const transport::Command& command);
  void buildMap(const transport::ObstacleMap& map);
  void replan(double t);
  void publish(double stamp, std::uint8_t status, const planning::PlanDiagnostics* diag);
  void log(const std::string& line) const;
  bool started() const { return started_; }
  Eigen::Matrix3d stateAt(double t) const;

  AgentOptions options_;
  scenario::Scenario scenario_;
  planning::PlannerParams params_;
  std::unique_ptr<planning::Planner> planner_;
  Eigen::Matrix3Xd desired_;
  Eigen::Vector3d goal_centre_ = Eigen::Vector3d::Zero();
  int agents_ = 0;

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<Endpoints> io_;
  std::unique_ptr<world::EsdfMap> esdf_;

  std::map<uint32_t, transport::AgentTrajectory> others_;  // latest valid trajectory per agent
  double created_s_ = 0.0;         // steady clock at creation: start-up milestones are logged after it
  bool logged_all_heard_ = false;  // "holds every other agent's trajectory" logged once
  planning::Trajectory committed_;  // what this agent flies
  std::uint32_t seq_ = 0;
  double sim_time_ = 0.0;
  bool clock_running_ = false;
  bool lockstep_ = false;
  bool started_ = false;
  bool stopped_ = false;
  double next_replan_ = 0.0;
  double phase_ = 0.0;

  // Fault injected by the world (a normal agent never knows who else is abnormal).
  transport::FaultType fault_ = transport::FaultType::kNone;
  double fault_until_ = 0.0;  // sim s; 0 = until the end
  bool fault_silent_ = false;  // silent / crash: publish nothing
  bool fault_crash_ = false;
  std::vector<double> fault_params_;
  Eigen::Vector3d fault_origin_ = Eigen::Vector3d::Zero();
  std::uint64_t wander_step_ = 0;

  // Statistics for the log.
  std::uint64_t plans_ = 0, plan_failures_ = 0, late_plans_ = 0;
};

}  // namespace flip::agent
