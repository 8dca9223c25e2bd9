// Bounded 26-connected A* over the signed distance field, with line-of-sight shortcutting.
#include "flip/planning/path_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace flip::planning {

namespace {
constexpr std::uint8_t kUnknown = 0, kFree = 1, kBlocked = 2, kClosed = 4;
}

const char* toString(PathStatus status) {
  switch (status) {
    case PathStatus::kOk:
      return "ok";
    case PathStatus::kStraightLine:
      return "straight line";
    case PathStatus::kGoalBlocked:
      return "goal blocked";
    case PathStatus::kNoPath:
      return "no path";
    case PathStatus::kTooManyExpansions:
      return "too many expansions";
    case PathStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

bool PathSearch::segmentClear(const DistanceField& field, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) const {
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / params_.check_step_m)));
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / steps);
    if (field.distance(p, nullptr) < params_.clearance_m) return false;
  }
  return true;
}

Eigen::Vector3d PathSearch::centre(int idx) const {
  const int x = idx % nx_, y = (idx / nx_) % ny_, z = idx / (nx_ * ny_);
  return origin_ + params_.resolution_m * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
}

bool PathSearch::cellFree(const DistanceField& field, int idx) {
  std::uint8_t& s = state_[idx];
  if ((s & 3) == kUnknown)
    s |= field.distance(centre(idx), nullptr) >= params_.clearance_m ? kFree : kBlocked;
  return (s & 3) == kFree;
}

void PathSearch::shortcut(const DistanceField& field, std::vector<Eigen::Vector3d>& path) const {
  if (path.size() < 3) return;
  std::vector<Eigen::Vector3d> out{path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    size_t j = path.size() - 1;
    while (j > i + 1 && !segmentClear(field, path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  path.swap(out);
}

PathResult PathSearch::search(const DistanceField& field, const Eigen::Vector3d& start,
                              const Eigen::Vector3d& goal) {
  PathResult result;
  if (!start.allFinite() || !goal.allFinite() || !(params_.resolution_m > 0.0)) return result;
  if (segmentClear(field, start, goal)) {
    result.status = PathStatus::kStraightLine;
    result.points = {start, goal};
    return result;
  }
  const double res = params_.resolution_m;
  Eigen::Vector3d lo = start.cwiseMin(goal).array() - params_.margin_m;
  Eigen::Vector3d hi = start.cwiseMax(goal).array() + params_.margin_m;
  lo.z() = std::min(params_.z_min, std::min(start.z(), goal.z()));
  hi.z() = std::max(params_.z_max, std::max(start.z(), goal.z()) + res);
  origin_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / res)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / res)));
  nz_ = std::max(1, static_cast<int>(std::ceil((hi.z() - lo.z()) / res)));
  const int n = nx_ * ny_ * nz_;
  g_.assign(n, std::numeric_limits<float>::infinity());
  parent_.assign(n, -1);
  state_.assign(n, kUnknown);

  auto cellOf = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d u = (p - origin_) / res;
    const int x = std::clamp(static_cast<int>(u.x()), 0, nx_ - 1);
    const int y = std::clamp(static_cast<int>(u.y()), 0, ny_ - 1);
    const int z = std::clamp(static_cast<int>(u.z()), 0, nz_ - 1);
    return index(x, y, z);
  };
  const int s_idx = cellOf(start);
  state_[s_idx] = kFree;  // the agent is where it is, even if too close to an obstacle
  int goal_idx = cellOf(goal);
  if (!cellFree(field, goal_idx)) {
    // Move the goal to the nearest free cell within the margin (ring search by distance).
    const int reach = static_cast<int>(std::ceil(params_.margin_m / res));
    int best = -1;
    double best_d = 1e18;
    const int gx = goal_idx % nx_, gy = (goal_idx / nx_) % ny_, gz = goal_idx / (nx_ * ny_);
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const int x = gx + dx, y = gy + dy, z = gz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) continue;
          const double d2 = dx * dx + dy * dy + dz * dz;
          if (d2 >= best_d) continue;
          if (cellFree(field, index(x, y, z))) {
            best_d = d2;
            best = index(x, y, z);
          }
        }
    if (best < 0) {
      result.status = PathStatus::kGoalBlocked;
      return result;
    }
    goal_idx = best;
  }
  const Eigen::Vector3d goal_point = goal_idx == cellOf(goal) ? goal : centre(goal_idx);

  using Entry = std::pair<float, int>;  // f, cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const Eigen::Vector3d goal_c = centre(goal_idx);
  auto h = [&](int idx) { return static_cast<float>((centre(idx) - goal_c).norm()); };
  g_[s_idx] = 0.0f;
  open.emplace(h(s_idx), s_idx);
  bool found = false;
  while (!open.empty()) {
    const auto [f, cur] = open.top();
    open.pop();
    if (state_[cur] & kClosed) continue;
    state_[cur] |= kClosed;
    if (cur == goal_idx) {
      found = true;
      break;
    }
    if (++result.expansions > params_.max_expansions) {
      result.status = PathStatus::kTooManyExpansions;
      return result;
    }
    const int cx = cur % nx_, cy = (cur / nx_) % ny_, cz = cur / (nx_ * ny_);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) continue;
          const int nb = index(x, y, z);
          if ((state_[nb] & kClosed) || !cellFree(field, nb)) continue;
          const float step =
              static_cast<float>(res * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
          const float g = g_[cur] + step;
          if (g < g_[nb]) {
            g_[nb] = g;
            parent_[nb] = cur;
            open.emplace(g + h(nb), nb);
          }
        }
  }
  if (!found) {
    result.status = PathStatus::kNoPath;
    return result;
  }
  std::vector<Eigen::Vector3d> rev;
  for (int c = parent_[goal_idx]; c >= 0 && c != s_idx; c = parent_[c]) rev.push_back(centre(c));
  result.points.push_back(start);
  result.points.insert(result.points.end(), rev.rbegin(), rev.rend());
  result.points.push_back(goal_point);
  shortcut(field, result.points);
  result.status = PathStatus::kOk;
  return result;
}

}  // namespace flip::planning
