// The 3D replay's frames (pure): the recorded positions and flags per row time, thinned to a
// budget of agent-frames, and per frame the desired formation at its optimal alignment (the
// inverse of e_dist's actual -> desired Sim(3), fitted on the normal agents present), which the
// page draws as ghost points.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace flip::report {

// One row time of positions.csv: column i = agent i (NaN when absent), flags per agent.
struct PositionFrame {
  double t = 0.0;
  Eigen::Matrix3Xd positions;
  std::vector<std::uint8_t> flags;
};

// The desired formation in force from from_t[k] on (ascending; formations[k] is 3 x N).
struct DesiredTimeline {
  std::vector<double> from_t;
  std::vector<Eigen::Matrix3Xd> formations;
  const Eigen::Matrix3Xd* at(double t) const;  // null before the first or when empty
};

struct ReplayFrames {
  int agents = 0;
  std::size_t stride = 1;  // every stride-th recorded frame is kept (the last one always)
  std::vector<double> t;
  std::vector<float> positions;     // frame-major [frame][agent][xyz], NaN when absent
  std::vector<float> ghost;         // same layout; NaN when no alignment (fewer than 3 agents)
  std::vector<std::uint8_t> flags;  // [frame][agent]
};

// Every frame of 120 agents x 60 s at 10 Hz (72 thousand) is kept: 2.3 MB of base64 Float32.
inline constexpr std::size_t kMaxReplayAgentFrames = 100000;

// Keeps every k-th frame, k the smallest with frames / k * agents <= max_agent_frames, plus the
// last. Frames whose width differs from the first's are skipped.
ReplayFrames buildReplayFrames(const std::vector<PositionFrame>& frames,
                               const DesiredTimeline& desired,
                               std::size_t max_agent_frames = kMaxReplayAgentFrames);

}  // namespace flip::report
