// OFPS, the optimal formation position sequence of one agent (FLIP paper Eq. 6-10): the others'
// predicted positions at each time stamp are registered to the desired formation by RANSAC Sim(3)
// (desired -> world) and the own desired position is mapped through it; the own agent is excluded.
#pragma once

#include "flip/planning/prediction.hpp"
#include "flip/planning/sim3.hpp"

#include <Eigen/Core>

#include <vector>

namespace flip::planning {

// What a stamp gets when registration is not possible (fewer than min_agents usable neighbours, or
// no RANSAC consensus). "Prior model" = the previous stamp's model, or for the first stamp the
// previous cycle's model nearest in time (from OfpsState); none on a cold start.
enum class OfpsFallback {
  kTranslate,  // prior rotation and scale (R = I, s = 1 without a prior), t matching the centroid
               // of the usable neighbours' desired positions to their predicted centroid
  kHoldModel,  // the prior model unchanged; no target without a prior
  kNone,       // no formation target at that stamp
};
const char* toString(OfpsFallback fallback);

struct OfpsParams {
  // Table I defaults (0.15 m, 0.99, 1000 iterations); the seed starts one RNG stream per call.
  // min_inliers 3: OFPS wants its own consensus size (min_inlier_fraction of the usable
  // neighbours, at least min_agents), so RANSAC's safer default of 4 would only refuse 3 agents.
  Sim3RansacParams ransac = [] {
    Sim3RansacParams p;
    p.min_inliers = 3;
    return p;
  }();
  // Fewer usable neighbours than this at a stamp -> fallback. At least 3 (a Sim(3) needs 3 points);
  // raise it to distrust tiny consensus sets in large swarms.
  int min_agents = 3;
  // A RANSAC consensus smaller than this fraction of the usable neighbours counts as no consensus
  // (a small consensus is more likely a coincidence than the formation); 0 accepts any consensus
  // of min_inliers.
  // Also passed to RANSAC as min_inlier_ratio, which caps the iterations per stamp when the swarm
  // is out of formation (0.3 -> at most 169 instead of max_iterations).
  double min_inlier_fraction = 0.3;
  // With at least min_agents usable neighbours but no RANSAC consensus (a loose formation, e.g.
  // agents pushed off their spots by obstacles), fit Eq. 6 (unsquared residuals) over all of them
  // by robustSim3() first; false goes straight to `fallback`.
  bool robust_fallback = true;
  // Which target a stamp gets without registration or robust fit (see OfpsFallback).
  OfpsFallback fallback = OfpsFallback::kTranslate;
  // Run the full Trajectory::check() on every neighbour's trajectory (about 0.1 us each, 10 % of an
  // OFPS call with 1000 agents). Off by default: the transport validates received trajectories,
  // a constant-time shape test always runs, and non-finite predictions are dropped at each stamp.
  bool validate_trajectories = false;
};

enum class OfpsStatus {
  kOk,
  kEmptyFormation,     // the desired formation has no columns
  kNonFiniteDesired,   // NaN or infinity in the desired formation
  kBadSelfSlot,        // self_slot outside [0, formation size)
  kNonFiniteStamp,     // NaN or infinity among the time stamps
  kInvalidParameters,  // min_agents < 3, min_inlier_fraction outside [0, 1], or bad RANSAC params
};
const char* toString(OfpsStatus status);

enum class OfpsStampStatus {
  kRegistered,           // RANSAC consensus (Eq. 9), OFP from Eq. 10
  kFallbackRobust,       // no consensus: robustSim3() over all usable neighbours (Eq. 6)
  kFallbackTranslation,  // OfpsFallback::kTranslate was applied
  kFallbackHold,         // OfpsFallback::kHoldModel was applied
  kNoTarget,             // no usable neighbour, or no fallback possible: valid = false
};
const char* toString(OfpsStampStatus status);

// One time stamp m of the sequence.
struct OfpsStamp {
  double time = 0.0;                              // absolute, s (the caller's stamp)
  Eigen::Vector3d ofp = Eigen::Vector3d::Zero();  // p#_i(m), world metres; meaningful when valid
  bool valid = false;                             // a formation target exists at this stamp
  Sim3 transform;                                 // desired -> world at this stamp
  int usable = 0;                                 // neighbours with a prediction at this stamp
  int inliers = 0;                                // RANSAC inliers (0 for fallbacks)
  int iterations = 0;                             // RANSAC hypotheses at this stamp
  OfpsStampStatus status = OfpsStampStatus::kNoTarget;
};

// Which neighbours were left out before prediction, and why.
struct NeighborScreening {
  int candidates = 0;  // neighbours that passed the screening
  int self = 0;        // entries with the own slot
  int bad_slot = 0;    // slot outside [0, formation size)
  int duplicate = 0;   // slot already taken by an earlier entry (the first one is kept)
  int invalid = 0;     // null or malformed trajectory (or failing check() when validating)
  int stale = 0;       // not fresh at the planning time (PredictionRule::max_age_s)
};

// Usable neighbours at one stamp: column k of positions is the prediction for slots[k].
struct StampPositions {
  double time = 0.0;
  std::vector<int> slots;
  Eigen::Matrix3Xd positions;
};

struct PredictedNeighbors {
  std::vector<StampPositions> stamps;  // one per requested stamp, in order
  NeighborScreening screening;
  std::vector<int> candidates;         // indices into the neighbour list that passed screening
  int usable_agents = 0;               // candidates with a prediction at one stamp at least
  std::vector<unsigned char> scratch;  // reused by the screening (slots taken)
};

struct NeighborFilter {
  int formation_size = 0;              // slots are valid in [0, formation_size)
  int self_slot = -1;                  // excluded (paper Eq. 6)
  bool validate_trajectories = false;  // as OfpsParams::validate_trajectories
  // Planning time: neighbours whose trajectory is not isFresh() at `now` are left out. computeOfps
  // uses the first stamp, which is the planning cycle's start time.
  double now = 0.0;
  const PredictionRule* rule = nullptr;  // freshness rule; null disables the freshness screen
};

// The prediction step of OFPS on its own (Eq. 7-8): screens the neighbours (stale ones out, by
// filter.rule), then predicts every candidate at every stamp (predictPosition); non-finite
// predictions are left out of that stamp. Reuses the buffers of `out`.
void predictNeighbors(const std::vector<Neighbor>& neighbors, const std::vector<double>& stamps,
                      const NeighborFilter& filter, PredictedNeighbors& out);

struct OfpsResult {
  OfpsStatus status = OfpsStatus::kOk;
  std::vector<OfpsStamp> stamps;  // one per requested stamp (empty unless status is kOk)
  int iterations = 0;             // RANSAC hypotheses over all stamps
  int usable_agents = 0;          // neighbours usable at one stamp at least
  int registered_stamps = 0;      // stamps with kRegistered
  int fallback_stamps = 0;        // stamps with a fallback target
  NeighborScreening screening;
};

// Kept by the caller between cycles: the last cycle's models (warm starts for temporal
// consistency) and scratch buffers. With the same neighbour count, the per-stamp work then
// allocates nothing; only the returned OfpsResult's vector is allocated per call.
struct OfpsState {
  std::vector<double> model_times;  // stamps of the last cycle that had a target, s
  std::vector<Sim3> models;         // their desired -> world transforms
  // Scratch, not state: reused by computeOfps.
  PredictedNeighbors prediction;
  Eigen::Matrix3Xd src;
  Sim3Ransac ransac;

  bool hasModel() const { return !models.empty(); }
  // Model of the last cycle nearest in time to t, or nullptr.
  const Sim3* nearestModel(double t) const;
  void reset() {
    model_times.clear();
    models.clear();
  }
};

// OFPS for the agent in self_slot at every absolute time in stamps; stamps[0] is the planning time
// (neighbours are screened for freshness there). desired: one column per slot, metres. state may
// be null (cold start, buffers allocated per call); otherwise its models warm start the first
// stamp and are replaced by this cycle's (kept when no stamp had a target). Never throws on bad
// data: see OfpsStatus (whole call) and OfpsStampStatus (per stamp).
OfpsResult computeOfps(const Eigen::Matrix3Xd& desired, int self_slot,
                       const std::vector<Neighbor>& neighbors, const std::vector<double>& stamps,
                       const PredictionRule& rule, const OfpsParams& params,
                       OfpsState* state = nullptr);

}  // namespace flip::planning
