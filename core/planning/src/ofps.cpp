// OFPS (FLIP paper Eq. 6-10): neighbour screening and prediction, per-stamp RANSAC Sim(3) with warm
// starts from the previous stamp and cycle, and the documented fallbacks for too few agents.
#include "flip/planning/ofps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace flip::planning {

const char* toString(OfpsFallback fallback) {
  switch (fallback) {
    case OfpsFallback::kTranslate:
      return "translate";
    case OfpsFallback::kHoldModel:
      return "hold model";
    case OfpsFallback::kNone:
      return "none";
  }
  return "unknown";
}

const char* toString(OfpsStatus status) {
  switch (status) {
    case OfpsStatus::kOk:
      return "ok";
    case OfpsStatus::kEmptyFormation:
      return "empty desired formation";
    case OfpsStatus::kNonFiniteDesired:
      return "non-finite desired formation";
    case OfpsStatus::kBadSelfSlot:
      return "own slot outside the formation";
    case OfpsStatus::kNonFiniteStamp:
      return "non-finite time stamp";
    case OfpsStatus::kInvalidParameters:
      return "invalid parameters";
  }
  return "unknown";
}

const char* toString(OfpsStampStatus status) {
  switch (status) {
    case OfpsStampStatus::kRegistered:
      return "registered";
    case OfpsStampStatus::kFallbackRobust:
      return "fallback: robust fit";
    case OfpsStampStatus::kFallbackTranslation:
      return "fallback: translation";
    case OfpsStampStatus::kFallbackHold:
      return "fallback: hold model";
    case OfpsStampStatus::kNoTarget:
      return "no target";
  }
  return "unknown";
}

const Sim3* OfpsState::nearestModel(double t) const {
  const Sim3* best = nullptr;
  double best_gap = 0.0;
  for (std::size_t k = 0; k < models.size() && k < model_times.size(); ++k) {
    const double gap = std::abs(model_times[k] - t);
    if (best == nullptr || gap < best_gap) {
      best = &models[k];
      best_gap = gap;
    }
  }
  return best;
}

namespace {

// Constant-time shape test that keeps every evaluation inside the coefficient matrix; the full
// Trajectory::check() (all coefficients finite, durations in range) is optional.
bool wellShaped(const Trajectory& t) {
  return t.pieceCount() > 0 && t.pieceCount() <= Trajectory::kMaxPieces &&
         t.coeffs().rows() == Trajectory::kCoeffsPerPiece * t.pieceCount() &&
         std::isfinite(t.startTime()) && std::isfinite(t.duration());
}

void screenNeighbors(const std::vector<Neighbor>& neighbors, const NeighborFilter& filter,
                     PredictedNeighbors& out) {
  NeighborScreening& s = out.screening;
  s = NeighborScreening{};
  out.candidates.clear();
  out.scratch.assign(filter.formation_size > 0 ? filter.formation_size : 0, 0);
  for (int i = 0; i < static_cast<int>(neighbors.size()); ++i) {
    const Neighbor& nb = neighbors[i];
    if (nb.slot == filter.self_slot) {
      ++s.self;
    } else if (nb.slot < 0 || nb.slot >= filter.formation_size) {
      ++s.bad_slot;
    } else if (out.scratch[nb.slot] != 0) {
      ++s.duplicate;
    } else if (nb.trajectory == nullptr || !wellShaped(*nb.trajectory) ||
               (filter.validate_trajectories && nb.trajectory->check() != TrajectoryCheck::kOk)) {
      ++s.invalid;
    } else if (filter.rule != nullptr && !isFresh(*nb.trajectory, filter.now, *filter.rule)) {
      ++s.stale;
    } else {
      out.scratch[nb.slot] = 1;
      out.candidates.push_back(i);
    }
  }
  s.candidates = static_cast<int>(out.candidates.size());
}

// Evaluates a trajectory at absolute times inside [start, end], remembering the piece so that
// ascending stamps cost one polynomial each (the value of Trajectory::positionAt up to rounding).
// Times outside return false: those go through the shared predictPosition() rule.
class PieceCursor {
 public:
  explicit PieceCursor(const Trajectory& t) : t_(t) {}
  bool position(double t_abs, double* p) {
    const double t_rel = t_abs - t_.startTime();
    if (!(t_rel >= 0.0 && t_rel <= t_.duration())) return false;
    const Eigen::VectorXd& durations = t_.durations();
    if (t_rel < begin_) {
      piece_ = 0;
      begin_ = 0.0;
    }
    while (piece_ < t_.pieceCount() - 1 && t_rel > begin_ + durations[piece_])
      begin_ += durations[piece_++];
    // Ascending-power quintic of the piece (trajectory.hpp), Estrin's scheme for a short chain.
    const double s = std::min(t_rel - begin_, durations[piece_]);
    const double s2 = s * s;
    const double s4 = s2 * s2;
    const Coefficients& c = t_.coeffs();
    const int r = Trajectory::kCoeffsPerPiece * piece_;
    for (int d = 0; d < 3; ++d) {
      p[d] = (c(r, d) + c(r + 1, d) * s) + s2 * (c(r + 2, d) + c(r + 3, d) * s) +
             s4 * (c(r + 4, d) + c(r + 5, d) * s);
    }
    return true;
  }

 private:
  const Trajectory& t_;
  int piece_ = 0;
  double begin_ = 0.0;  // relative start time of piece_
};

bool validParams(const OfpsParams& p) {
  return p.min_agents >= 3 && p.min_inlier_fraction >= 0.0 && p.min_inlier_fraction <= 1.0 &&
         isValid(p.ransac);
}

OfpsStatus checkInputs(const Eigen::Matrix3Xd& desired, int self_slot,
                       const std::vector<double>& stamps, const OfpsParams& params) {
  if (desired.cols() == 0) return OfpsStatus::kEmptyFormation;
  if (!desired.allFinite()) return OfpsStatus::kNonFiniteDesired;
  if (self_slot < 0 || self_slot >= desired.cols()) return OfpsStatus::kBadSelfSlot;
  for (const double t : stamps) {
    if (!std::isfinite(t)) return OfpsStatus::kNonFiniteStamp;
  }
  if (!validParams(params)) return OfpsStatus::kInvalidParameters;
  return OfpsStatus::kOk;
}

// Fallback target at one stamp (see OfpsFallback); leaves out.status at kNoTarget when none.
void applyFallback(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, const Sim3* prior,
                   OfpsFallback fallback, OfpsStamp& out) {
  out.status = OfpsStampStatus::kNoTarget;
  if (fallback == OfpsFallback::kHoldModel && prior != nullptr) {
    out.transform = *prior;
    out.status = OfpsStampStatus::kFallbackHold;
  } else if (fallback == OfpsFallback::kTranslate && src.cols() > 0) {
    Sim3 t = prior != nullptr ? *prior : Sim3{};
    t.translation = dst.rowwise().mean() - t.scale * (t.rotation * src.rowwise().mean());
    out.transform = t;
    out.status = OfpsStampStatus::kFallbackTranslation;
  }
}

}  // namespace

void predictNeighbors(const std::vector<Neighbor>& neighbors, const std::vector<double>& stamps,
                      const NeighborFilter& filter, PredictedNeighbors& out) {
  screenNeighbors(neighbors, filter, out);
  const int n = static_cast<int>(out.candidates.size());
  const int stamp_count = static_cast<int>(stamps.size());
  out.stamps.resize(stamp_count);
  for (int m = 0; m < stamp_count; ++m) {
    StampPositions& sp = out.stamps[m];
    sp.time = stamps[m];
    sp.slots.clear();
    sp.slots.reserve(n);
    if (sp.positions.cols() != n) sp.positions.resize(3, n);
  }
  // Neighbour-major, so each trajectory's coefficients are read while they are in cache.
  out.usable_agents = 0;
  for (int k = 0; k < n; ++k) {
    const Neighbor& nb = neighbors[out.candidates[k]];
    PieceCursor cursor(*nb.trajectory);
    bool used = false;
    for (int m = 0; m < stamp_count; ++m) {
      // Written straight into the next free column (kept only if finite): going through an
      // Eigen::Vector3d temporary costs a store-forwarding stall per evaluation.
      StampPositions& sp = out.stamps[m];
      double* p = sp.positions.data() + 3 * sp.slots.size();
      if (!cursor.position(stamps[m], p)) {
        const std::optional<Eigen::Vector3d> q = predictPosition(*nb.trajectory, stamps[m]);
        if (!q.has_value()) continue;
        p[0] = q->x();
        p[1] = q->y();
        p[2] = q->z();
      }
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      sp.slots.push_back(nb.slot);
      used = true;
    }
    out.usable_agents += used ? 1 : 0;
  }
  for (StampPositions& sp : out.stamps) {
    const auto count = static_cast<Eigen::Index>(sp.slots.size());
    if (count != sp.positions.cols()) sp.positions.conservativeResize(3, count);
  }
}

OfpsResult computeOfps(const Eigen::Matrix3Xd& desired, int self_slot,
                       const std::vector<Neighbor>& neighbors, const std::vector<double>& stamps,
                       const PredictionRule& rule, const OfpsParams& params, OfpsState* state) {
  OfpsResult result;
  result.status = checkInputs(desired, self_slot, stamps, params);
  if (result.status != OfpsStatus::kOk) return result;
  OfpsState local;
  OfpsState& st = state != nullptr ? *state : local;

  // Eq. 7-8: the other agents' positions at every stamp.
  const NeighborFilter filter{static_cast<int>(desired.cols()), self_slot,
                              params.validate_trajectories, stamps.empty() ? 0.0 : stamps.front(),
                              &rule};
  predictNeighbors(neighbors, stamps, filter, st.prediction);
  result.screening = st.prediction.screening;
  result.usable_agents = st.prediction.usable_agents;

  // Eq. 9-10 per stamp, each warm started from the previous stamp (or the last cycle).
  // RANSAC need not look for a consensus smaller than OFPS would accept (bounds the iterations
  // when the swarm is out of formation: 169 instead of 1000 for the default 0.3).
  Sim3RansacParams ransac = params.ransac;
  ransac.min_inlier_ratio = std::max(ransac.min_inlier_ratio, params.min_inlier_fraction);
  if (ransac.min_inlier_ratio >= 1.0) ransac.min_inlier_ratio = 0.0;
  st.ransac.setParams(ransac);
  const Eigen::Vector3d own_desired = desired.col(self_slot);
  result.stamps.resize(stamps.size());
  Sim3 prior;
  bool have_prior = false;
  bool seeded = false;
  for (int m = 0; m < static_cast<int>(stamps.size()); ++m) {
    const StampPositions& sp = st.prediction.stamps[m];
    OfpsStamp& out = result.stamps[m];
    out.time = stamps[m];
    const int n = static_cast<int>(sp.slots.size());
    out.usable = n;
    if (!have_prior && st.nearestModel(out.time) != nullptr) {
      prior = *st.nearestModel(out.time);
      have_prior = true;
    }
    if (st.src.cols() != n) st.src.resize(3, n);
    for (int k = 0; k < n; ++k) st.src.col(k) = desired.col(sp.slots[k]);

    bool registered = false;
    if (n >= params.min_agents) {
      // One RNG stream over the whole call: seeded at the first registration, then continued.
      const Sim3Estimate& e =
          st.ransac.estimate(st.src, sp.positions, have_prior ? &prior : nullptr, !seeded);
      seeded = true;
      out.iterations = e.iterations;
      result.iterations += e.iterations;
      const int inliers = static_cast<int>(e.inliers.size());
      if (e.status == Sim3Status::kOk && inliers >= params.min_inlier_fraction * n) {
        out.transform = e.transform;
        out.inliers = inliers;
        out.status = OfpsStampStatus::kRegistered;
        registered = true;
      }
    }
    if (!registered && n >= params.min_agents && params.robust_fallback) {
      const UmeyamaResult fit = robustSim3(st.src, sp.positions);
      if (fit.status == Sim3Status::kOk && fit.transform.scale >= params.ransac.min_scale &&
          fit.transform.scale <= params.ransac.max_scale) {
        out.transform = fit.transform;
        out.status = OfpsStampStatus::kFallbackRobust;
      }
    }
    if (!registered && out.status == OfpsStampStatus::kNoTarget) {
      applyFallback(st.src, sp.positions, have_prior ? &prior : nullptr, params.fallback, out);
    }
    if (out.status == OfpsStampStatus::kNoTarget) continue;
    out.valid = true;
    out.ofp = out.transform.apply(own_desired);
    prior = out.transform;
    have_prior = true;
    ++(registered ? result.registered_stamps : result.fallback_stamps);
  }

  if (result.registered_stamps + result.fallback_stamps > 0) {
    st.model_times.clear();
    st.models.clear();
    for (const OfpsStamp& s : result.stamps) {
      if (!s.valid) continue;
      st.model_times.push_back(s.time);
      st.models.push_back(s.transform);
    }
  }
  return result;
}

}  // namespace flip::planning
