// OFPS (FLIP paper Eq. 6-10): neighbour screening and prediction, per-stamp RANSAC Sim(3) with warm
// starts from the previous stamp and cycle, and the documented fallbacks for too few agents.
#include "flip/planning/ofps.hpp"

#include <cmath>
#include <cstdint>

namespace flip::planning {

const char* toString(OfpsFallback fallback) {
  switch (fallback) {
    case OfpsFallback::kTranslate: return "translate";
    case OfpsFallback::kHoldModel: return "hold model";
    case OfpsFallback::kNone: return "none";
  }
  return "unknown";
}

const char* toString(OfpsStatus status) {
  switch (status) {
    case OfpsStatus::kOk: return "ok";
    case OfpsStatus::kEmptyFormation: return "empty desired formation";
    case OfpsStatus::kNonFiniteDesired: return "non-finite desired formation";
    case OfpsStatus::kBadSelfSlot: return "own slot outside the formation";
    case OfpsStatus::kNonFiniteStamp: return "non-finite time stamp";
    case OfpsStatus::kInvalidParameters: return "invalid parameters";
  }
  return "unknown";
}

const char* toString(OfpsStampStatus status) {
  switch (status) {
    case OfpsStampStatus::kRegistered: return "registered";
    case OfpsStampStatus::kFallbackTranslation: return "fallback: translation";
    case OfpsStampStatus::kFallbackHold: return "fallback: hold model";
    case OfpsStampStatus::kNoTarget: return "no target";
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
    } else if (nb.trajectory == nullptr ||
               (filter.validate_trajectories && nb.trajectory->check() != TrajectoryCheck::kOk)) {
      ++s.invalid;
    } else {
      out.scratch[nb.slot] = 1;
      out.candidates.push_back(i);
    }
  }
  s.candidates = static_cast<int>(out.candidates.size());
}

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

// Different but reproducible sample sequences per stamp.
std::uint64_t stampSeed(std::uint64_t seed, int stamp) {
  return seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(stamp + 1));
}

}  // namespace

void predictNeighbors(const std::vector<Neighbor>& neighbors, const std::vector<double>& stamps,
                      const PredictionRule& rule, const NeighborFilter& filter,
                      PredictedNeighbors& out) {
  screenNeighbors(neighbors, filter, out);
  const int n = static_cast<int>(out.candidates.size());
  out.scratch.assign(n, 0);  // now: candidate k was usable at some stamp
  out.stamps.resize(stamps.size());
  for (std::size_t m = 0; m < stamps.size(); ++m) {
    StampPositions& sp = out.stamps[m];
    sp.time = stamps[m];
    sp.slots.clear();
    sp.slots.reserve(n);
    if (sp.positions.cols() != n) sp.positions.resize(3, n);
    int count = 0;
    for (int k = 0; k < n; ++k) {
      const Neighbor& nb = neighbors[out.candidates[k]];
      const std::optional<Eigen::Vector3d> p = predictPosition(*nb.trajectory, stamps[m], rule);
      if (!p.has_value() || !p->allFinite()) continue;
      sp.positions.col(count++) = *p;
      sp.slots.push_back(nb.slot);
      out.scratch[k] = 1;
    }
    if (count != n) sp.positions.conservativeResize(3, count);
  }
  out.usable_agents = 0;
  for (const unsigned char used : out.scratch) out.usable_agents += used;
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
                              params.validate_trajectories};
  predictNeighbors(neighbors, stamps, rule, filter, st.prediction);
  result.screening = st.prediction.screening;
  result.usable_agents = st.prediction.usable_agents;

  // Eq. 9-10 per stamp, each warm started from the previous stamp (or the last cycle).
  st.ransac.setParams(params.ransac);
  const Eigen::Vector3d own_desired = desired.col(self_slot);
  result.stamps.resize(stamps.size());
  Sim3 prior;
  bool have_prior = false;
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
      st.ransac.setSeed(stampSeed(params.ransac.seed, m));
      const Sim3Estimate& e = st.ransac.estimate(st.src, sp.positions, have_prior ? &prior : nullptr);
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
    if (!registered) applyFallback(st.src, sp.positions, have_prior ? &prior : nullptr, params.fallback, out);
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
