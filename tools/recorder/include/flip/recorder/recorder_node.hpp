// flip_recorder's DDS side: one participant with readers of every runtime topic, feeding the
// Recorder from a wait loop until told to stop.
#pragma once

#include "flip/recorder/options.hpp"
#include "flip/recorder/recorder.hpp"
#include "flip/transport/overrides.hpp"
#include "flip/transport/participant.hpp"

#include <atomic>
#include <memory>

namespace flip::recorder {

class RecorderNode {
 public:
  // Loads the scenario, opens the files and creates the participant and its readers.
  // `dds`: the FLIP_DDS_* overrides main() read.
  static Result<std::unique_ptr<RecorderNode>> create(const Options& options,
                                                      const transport::TransportOverrides& dds);

  // Takes and records samples until `stop` is set (polled at least every 50 ms), then writes
  // the final files. Errors: the final files could not be written.
  Status run(const std::atomic<bool>& stop);

 private:
  RecorderNode() = default;
  void drain(double wall_s);
  void logLimited(const std::string& message, double wall_s);

  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Reader<protocol::ClockTick>> clock_;
  std::unique_ptr<transport::Reader<protocol::GroundTruth>> ground_truth_;
  std::unique_ptr<transport::Reader<protocol::AgentTrajectory>> trajectories_;
  std::unique_ptr<transport::Reader<protocol::Event>> events_;
  std::unique_ptr<transport::Reader<protocol::Command>> commands_;
  std::unique_ptr<transport::Reader<protocol::ObstacleMap>> map_;
  std::string last_log_;
  double last_log_s_ = -1e9;
};

}  // namespace flip::recorder
