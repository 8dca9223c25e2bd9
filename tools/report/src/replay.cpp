#include "flip/report/replay.hpp"

#include "flip/planning/metrics.hpp"
#include "flip/protocol/messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flip::report {

const Eigen::Matrix3Xd* DesiredTimeline::at(double t) const {
  const Eigen::Matrix3Xd* current = nullptr;
  for (std::size_t k = 0; k < from_t.size() && k < formations.size(); ++k) {
    if (from_t[k] <= t) current = &formations[k];
  }
  return current;
}

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

void appendGhost(const PositionFrame& frame, const Eigen::Matrix3Xd* desired,
                 std::vector<float>& ghost) {
  const auto n = frame.positions.cols();
  const std::size_t begin = ghost.size();
  ghost.resize(begin + static_cast<std::size_t>(3 * n), kNaNf);
  if (desired == nullptr || desired->cols() != n) return;
  std::vector<bool> include(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto flags = i < static_cast<Eigen::Index>(frame.flags.size())
                           ? frame.flags[static_cast<std::size_t>(i)]
                           : std::uint8_t{0};
    include[static_cast<std::size_t>(i)] =
        frame.positions.col(i).allFinite() && (flags & protocol::kAgentAbnormal) == 0;
  }
  const planning::FormationError fit =
      planning::formationErrorMasked(frame.positions, *desired, include);
  if (!planning::hasValue(fit.status) || !(fit.alignment.scale > 0.0)) return;
  // desired = s R p + t, so the desired slot i sits in the world at R^T (d_i - t) / s.
  const planning::Sim3& a = fit.alignment;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d world =
        a.rotation.transpose() * (desired->col(i) - a.translation) / a.scale;
    for (int k = 0; k < 3; ++k) {
      ghost[begin + static_cast<std::size_t>(3 * i + k)] = static_cast<float>(world[k]);
    }
  }
}

}  // namespace

ReplayFrames buildReplayFrames(const std::vector<PositionFrame>& frames,
                               const DesiredTimeline& desired, std::size_t max_agent_frames) {
  ReplayFrames out;
  if (frames.empty()) return out;
  const auto n = frames.front().positions.cols();
  out.agents = static_cast<int>(n);
  const std::size_t per_frame = std::max<std::size_t>(1, static_cast<std::size_t>(n));
  const std::size_t budget = std::max<std::size_t>(2, max_agent_frames / per_frame);
  out.stride = (frames.size() + budget - 1) / budget;
  if (out.stride == 0) out.stride = 1;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const bool last = f + 1 == frames.size();
    if (f % out.stride != 0 && !last) continue;
    const PositionFrame& frame = frames[f];
    if (frame.positions.cols() != n) continue;
    out.t.push_back(frame.t);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double v = frame.positions(k, i);
        out.positions.push_back(std::isfinite(v) ? static_cast<float>(v) : kNaNf);
      }
      out.flags.push_back(i < static_cast<Eigen::Index>(frame.flags.size())
                              ? frame.flags[static_cast<std::size_t>(i)]
                              : std::uint8_t{0});
    }
    appendGhost(frame, desired.at(frame.t), out.ghost);
  }
  return out;
}

}  // namespace flip::report
