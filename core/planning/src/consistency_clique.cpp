// Pairwise distance consistency under a median scale, then a maximum clique: exact branch and
// bound on 64-bit sets for small swarms, min-degree peeling (a k-core style greedy) beyond.
#include "flip/planning/consistency_clique.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace flip::planning {

namespace {

// Desired points closer than this (m) make the distance ratio meaningless.
constexpr double kMinDesiredDistance = 1e-9;

using Adjacency = std::vector<std::vector<char>>;

// Removes the agent of least consistency degree (ties: lower index) until the rest is a clique.
std::vector<int> peel(const Adjacency& adj) {
  const int n = static_cast<int>(adj.size());
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  std::vector<char> alive(static_cast<std::size_t>(n), 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) degree[i] += adj[i][j];
  }
  for (int left = n; left > 1; --left) {
    int worst = -1;
    for (int i = 0; i < n; ++i) {
      if (alive[i] && (worst < 0 || degree[i] < degree[worst])) worst = i;
    }
    if (degree[worst] == left - 1) break;  // every survivor is consistent with every other
    alive[worst] = 0;
    for (int j = 0; j < n; ++j) {
      if (alive[j] && adj[worst][j]) --degree[j];
    }
  }
  std::vector<int> members;
  for (int i = 0; i < n; ++i) {
    if (alive[i]) members.push_back(i);
  }
  return members;
}

// Branch and bound over candidate sets: a branch whose clique plus every candidate cannot beat the
// best is cut.
class ExactClique {
 public:
  ExactClique(const std::vector<std::uint64_t>& adj, std::uint64_t best, int budget)
      : adj_(adj), best_(best), best_size_(std::popcount(best)), budget_(budget) {}

  // False when the budget ran out (best() is then the largest clique seen).
  bool run(std::uint64_t all) {
    expand(0, all);
    return branches_ <= budget_;
  }
  std::uint64_t best() const { return best_; }
  int branches() const { return branches_; }

 private:
  void expand(std::uint64_t clique, std::uint64_t candidates) {
    if (++branches_ > budget_) return;
    if (candidates == 0) {
      if (std::popcount(clique) > best_size_) {
        best_ = clique;
        best_size_ = std::popcount(clique);
      }
      return;
    }
    while (candidates != 0) {
      if (std::popcount(clique) + std::popcount(candidates) <= best_size_) return;
      if (branches_ > budget_) return;
      const int v = std::countr_zero(candidates);
      const std::uint64_t bit = std::uint64_t{1} << v;
      expand(clique | bit, candidates & adj_[static_cast<std::size_t>(v)]);
      candidates &= ~bit;
    }
  }

  const std::vector<std::uint64_t>& adj_;
  std::uint64_t best_;
  int best_size_;
  int budget_;
  int branches_ = 0;
};

std::vector<int> allOf(int n) {
  std::vector<int> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out[i] = i;
  return out;
}

}  // namespace

const char* toString(ConsistencyStatus status) {
  switch (status) {
    case ConsistencyStatus::kExact:
      return "exact";
    case ConsistencyStatus::kGreedy:
      return "greedy";
    case ConsistencyStatus::kTooFew:
      return "fewer than 3 agents";
    case ConsistencyStatus::kBadInput:
      return "bad input";
  }
  return "unknown";
}

ConsistentSet maxConsistentSet(const Eigen::Matrix3Xd& actual, const Eigen::Matrix3Xd& desired,
                               const ConsistencyParams& params) {
  ConsistentSet out;
  const int n = static_cast<int>(actual.cols());
  out.members = allOf(n);
  if (desired.cols() != n || !actual.allFinite() || !desired.allFinite()) {
    out.status = ConsistencyStatus::kBadInput;
    return out;
  }
  if (n < 3) return out;
  // 1. The common scale: median ratio of predicted to desired pair distances.
  Eigen::MatrixXd d(n, n), dd(n, n);
  std::vector<double> ratios;
  ratios.reserve(static_cast<std::size_t>(n) * (n - 1) / 2);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      d(i, j) = (actual.col(i) - actual.col(j)).norm();
      dd(i, j) = (desired.col(i) - desired.col(j)).norm();
      if (dd(i, j) < kMinDesiredDistance) {
        out.status = ConsistencyStatus::kBadInput;
        return out;
      }
      ratios.push_back(d(i, j) / dd(i, j));
    }
  }
  const auto mid = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), mid, ratios.end());
  out.scale = *mid;
  // 2. The consistency graph.
  Adjacency adj(static_cast<std::size_t>(n), std::vector<char>(static_cast<std::size_t>(n), 0));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (std::abs(d(i, j) - out.scale * dd(i, j)) <= params.tolerance_m) {
        adj[i][j] = adj[j][i] = 1;
        ++out.consistent_pairs;
      }
    }
  }
  // 3. The greedy clique; then, for small swarms, the exact one starting from it.
  out.members = peel(adj);
  out.status = ConsistencyStatus::kGreedy;
  if (n > std::min(params.exact_max_agents, 64)) return out;
  std::vector<std::uint64_t> bits(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (adj[i][j]) bits[i] |= std::uint64_t{1} << j;
    }
  }
  std::uint64_t greedy = 0;
  for (const int m : out.members) greedy |= std::uint64_t{1} << m;
  const std::uint64_t all = n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  ExactClique search(bits, greedy, params.max_branches);
  const bool complete = search.run(all);
  out.branches = search.branches();
  out.members.clear();
  for (int i = 0; i < n; ++i) {
    if ((search.best() >> i) & 1U) out.members.push_back(i);
  }
  if (complete) out.status = ConsistencyStatus::kExact;
  return out;
}

}  // namespace flip::planning
