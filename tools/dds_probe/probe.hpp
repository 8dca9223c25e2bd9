// flip_dds_probe's two roles: the parent spawns N child processes (one DDS participant each)
// in their own process group and samples /proc; each child publishes and takes trajectories.
#pragma once

#include <cstdint>
#include <string>

#include "flip/transport/overrides.hpp"

namespace flip::tools {

struct ProbeOptions {
  uint32_t procs = 20;      // participants (all agents, full mesh)
  double rate_hz = 1.0;     // trajectories per second per process
  double warmup_s = 20.0;   // s from spawn to the measurement window
  double window_s = 20.0;   // s of measurement
  uint32_t domain = 90;     // DDS domain of the probe run
  int pieces = 8;           // trajectory pieces (18 doubles each)
  std::string profile;      // extra Fast DDS XML (candidate QoS), empty = shipped profile
  double loss = 0.0;        // emulated loss on every link
  double latency_ms = 0.0;  // emulated mean latency on every link
  double jitter_ms = 0.0;
  std::string out_dir;  // per-child results; empty = a temporary directory
  std::string label = "shipped profile";
  uint32_t batch = 0;                 // spawn in batches of this many (0 = all at once)
  double batch_gap_s = 0.0;           // s between batches
  transport::TransportOverrides dds;  // FLIP_DDS_*, read by main() (children inherit them)
  // Child only.
  uint32_t index = 0;
  int64_t t0_ns = 0;  // CLOCK_REALTIME of the spawn, ns
  int64_t window_start_ns = 0;
  int64_t window_end_ns = 0;
  std::string out_file;
};

// Parses "flip_dds_probe run|child --key value ..."; returns the role or "" on error.
std::string parseProbeOptions(int argc, char** argv, ProbeOptions& options);

int runProbeChild(const ProbeOptions& options);
int runProbeParent(const ProbeOptions& options, const std::string& self_exe);

int64_t wallNowNs();

}  // namespace flip::tools
