// The sparse formation graph: contour, nearest neighbours, rigidity, then the shortest edges.
#include "flip/planning/formation_graph.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <tuple>
#include <vector>

namespace flip::planning {

namespace {

// Directions probed for hull vertices (a Fibonacci sphere): enough that every vertex of the
// formations here (at most a few dozen) is the strict maximum along one of them.
constexpr int kDirections = 512;
// Each contour agent is joined to this many of the nearest other contour agents: 3 gives a closed
// ring on a planar outline and the edges of the hull's faces on a solid one.
constexpr int kContourNeighbours = 3;

struct Edge {
  double d2;  // squared length, m^2 (exact, so ties break the same everywhere)
  int i, j;   // i < j
  bool operator<(const Edge& o) const { return std::tie(d2, i, j) < std::tie(o.d2, o.i, o.j); }
};

class Components {
 public:
  explicit Components(int n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  // True when a and b were in different components (now joined).
  bool join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[std::max(a, b)] = std::min(a, b);
    return true;
  }

 private:
  std::vector<int> parent_;
};

// The rows of the graph's rigidity matrix (edge i-j: p_i - p_j in agent i's columns, p_j - p_i in
// agent j's) as an orthonormal basis. An edge whose row leaves a residual outside the basis is
// independent: it removes a flex. f is flat along exactly the flexes of the mask's framework (plus
// scale), so a mask whose rank reaches the formation's full rank pins the shape.
class RigidityBasis {
 public:
  explicit RigidityBasis(const Eigen::Matrix3Xd& p)
      : p_(p), basis_(3 * p.cols(), 0), row_(3 * p.cols()) {}
  int rank() const { return static_cast<int>(basis_.cols()); }
  // Adds the edge's row when independent; true then.
  bool add(int i, int j) {
    row_.setZero();
    const Eigen::Vector3d d = p_.col(i) - p_.col(j);
    row_.segment<3>(3 * i) = d;
    row_.segment<3>(3 * j) = -d;
    const double norm = row_.norm();
    for (int pass = 0; pass < 2; ++pass) row_ -= basis_ * (basis_.transpose() * row_);
    if (!(row_.norm() > kIndependent * norm)) return false;
    basis_.conservativeResize(Eigen::NoChange, basis_.cols() + 1);
    basis_.rightCols<1>() = row_ / row_.norm();
    return true;
  }

 private:
  static constexpr double kIndependent = 1e-8;  // relative residual of an independent row
  const Eigen::Matrix3Xd& p_;
  Eigen::MatrixXd basis_;
  Eigen::VectorXd row_;
};

// The rank of the complete graph's rigidity matrix: d N - d (d + 1) / 2 for N points spanning d
// dimensions (every pair when N <= d).
int fullRigidityRank(const Eigen::Matrix3Xd& p) {
  const Eigen::Index n = p.cols();
  const Eigen::Matrix3Xd centred = p.colwise() - p.rowwise().mean();
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(centred * centred.transpose()).eigenvalues();
  int d = 0;
  for (int k = 0; k < 3; ++k) d += spread[k] > 1e-12 * std::max(spread[2], 1e-300);
  if (n <= d) return static_cast<int>(n * (n - 1) / 2);
  return static_cast<int>(d * n - d * (d + 1) / 2);
}

// The agents that are the strict maximum of p . u for some probe direction u: vertices of the
// convex hull (of the outline, for a planar formation).
std::vector<bool> contourAgents(const Eigen::Matrix3Xd& p) {
  const int n = static_cast<int>(p.cols());
  std::vector<bool> on(static_cast<std::size_t>(n), false);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kDirections; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kDirections;
    const double r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d u(r * std::cos(golden * k), r * std::sin(golden * k), z);
    int best = 0;
    for (int a = 1; a < n; ++a) {
      if (p.col(a).dot(u) > p.col(best).dot(u)) best = a;
    }
    on[static_cast<std::size_t>(best)] = true;
  }
  return on;
}

}  // namespace

const char* toString(FormationGraphStatus status) {
  switch (status) {
    case FormationGraphStatus::kOk:
      return "ok";
    case FormationGraphStatus::kTooFewAgents:
      return "fewer than 2 agents";
    case FormationGraphStatus::kNonFinite:
      return "non-finite desired position";
    case FormationGraphStatus::kBadFraction:
      return "edge fraction outside (0, 1]";
  }
  return "unknown";
}

FormationGraph sparseFormationGraph(const Eigen::Matrix3Xd& desired, double edge_fraction) {
  FormationGraph g;
  const int n = static_cast<int>(desired.cols());
  if (n < 2) return g;
  if (!desired.allFinite()) {
    g.status = FormationGraphStatus::kNonFinite;
    return g;
  }
  if (!(edge_fraction > 0.0 && edge_fraction <= 1.0)) {
    g.status = FormationGraphStatus::kBadFraction;
    return g;
  }
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(n) * (n - 1) / 2);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j)
      edges.push_back({(desired.col(i) - desired.col(j)).squaredNorm(), i, j});
  }
  std::sort(edges.begin(), edges.end());
  g.mask = EdgeMask::Zero(n, n);
  Components components(n);
  auto add = [&](int i, int j) {
    if (g.mask(i, j) != 0.0) return;
    g.mask(i, j) = g.mask(j, i) = 1.0;
    components.join(i, j);
    ++g.edges;
  };
  // Joins a to its `count` nearest others (among the flagged ones, if given); ties: lower index.
  std::vector<std::pair<double, int>> others;
  auto nearest = [&](int a, const std::vector<bool>* among, int count) {
    others.clear();
    for (int b = 0; b < n; ++b) {
      if (b == a || (among != nullptr && !(*among)[static_cast<std::size_t>(b)])) continue;
      others.emplace_back((desired.col(a) - desired.col(b)).squaredNorm(), b);
    }
    const auto k = std::min(others.size(), static_cast<std::size_t>(count));
    std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(k),
                      others.end());
    for (std::size_t m = 0; m < k; ++m) add(a, others[m].second);
  };
  // 1. The outer contour: the hull's vertices, each joined to its nearest fellow vertices.
  const std::vector<bool> contour = contourAgents(desired);
  for (int a = 0; a < n; ++a) {
    if (!contour[static_cast<std::size_t>(a)]) continue;
    ++g.contour_agents;
    nearest(a, &contour, kContourNeighbours);
  }
  // 2. Every agent's nearest neighbour.
  for (int a = 0; a < n; ++a) nearest(a, nullptr, 1);
  // 3. Rigid: the shortest edges that remove a flex, until none is left (a greedy basis of the
  //    rigidity matroid). A rigid graph is connected; the Kruskal pass only guards the numerics.
  RigidityBasis rigidity(desired);
  for (const Edge& e : edges) {
    if (g.mask(e.i, e.j) != 0.0) rigidity.add(e.i, e.j);
  }
  const int full_rank = fullRigidityRank(desired);
  for (const Edge& e : edges) {
    if (rigidity.rank() >= full_rank) break;
    if (g.mask(e.i, e.j) == 0.0 && rigidity.add(e.i, e.j)) add(e.i, e.j);
  }
  g.rigid = rigidity.rank() >= full_rank;
  for (const Edge& e : edges) {
    if (components.find(e.i) != components.find(e.j)) add(e.i, e.j);
  }
  g.required_edges = g.edges;
  // 4. The shortest remaining edges up to the fraction.
  const int all = n * (n - 1) / 2;
  g.target_edges = std::max(n - 1, static_cast<int>(std::ceil(edge_fraction * all - 1e-9)));
  for (const Edge& e : edges) {
    if (g.edges >= g.target_edges) break;
    add(e.i, e.j);
  }
  g.status = FormationGraphStatus::kOk;
  return g;
}

}  // namespace flip::planning
