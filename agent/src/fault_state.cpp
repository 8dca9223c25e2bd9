// A fault's life on the agent: assignment, expiry, and the motion it flies.
#include "flip/agent/fault_state.hpp"

#include "flip/agent/motion.hpp"

namespace flip::agent {

using protocol::FaultKind;

void FaultState::assign(const protocol::Fault& fault, double start_s,
                        const Eigen::Vector3d& position) {
  fault_ = fault;
  end_s_ =
      fault.duration_s > 0.0 ? start_s + fault.duration_s : std::numeric_limits<double>::infinity();
  origin_ = position;
  wander_step_ = 0;
}

bool FaultState::expire(double now) {
  if (!active() || now < end_s_) {
    return false;
  }
  fault_ = protocol::Fault{};
  end_s_ = std::numeric_limits<double>::infinity();
  return true;
}

bool FaultState::publishes() const {
  return fault_.kind != FaultKind::kSilent && fault_.kind != FaultKind::kCrash;
}

bool FaultState::plans() const {
  return fault_.kind == FaultKind::kNone || fault_.kind == FaultKind::kIgnoreFormation;
}

std::optional<planning::Trajectory> FaultState::motion(const Eigen::Matrix3d& state, double t_start,
                                                       double horizon_s) {
  switch (fault_.kind) {
    case FaultKind::kHover:
      return hoverTrajectory(state.col(0), t_start, horizon_s);
    case FaultKind::kDrift:
      return driftTrajectory(state.col(0), fault_.drift_velocity_mps, t_start, horizon_s);
    case FaultKind::kWander: {
      const Eigen::Vector3d target =
          wanderTarget(origin_, fault_.wander_radius_m, fault_.wander_seed, wander_step_++);
      return restToRestTrajectory(state, target, fault_.wander_speed_mps, t_start, horizon_s);
    }
    case FaultKind::kNone:
    case FaultKind::kIgnoreFormation:
    case FaultKind::kSilent:
    case FaultKind::kCrash:
      break;
  }
  return std::nullopt;
}

}  // namespace flip::agent
