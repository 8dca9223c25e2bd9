// Desired formation shapes: construction rules, slot order and input checks (see formations.hpp).
#include "flip/planning/formations.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace flip::planning {

namespace {

constexpr double kPi = std::numbers::pi;

Error specError(FormationShape shape, const std::string& what) {
  return Error{std::string("formation(") + toString(shape) + "): " + what};
}

Eigen::Matrix3Xd centred(Eigen::Matrix3Xd p) {
  if (p.cols() > 0) p.colwise() -= p.rowwise().mean();
  return p;
}

// Uniformly scales p so that its closest pair is `spacing` apart (p needs >= 2 distinct points).
Eigen::Matrix3Xd scaledToSpacing(const Eigen::Matrix3Xd& p, double spacing) {
  return p * (spacing / minPairwiseDistance(p));
}

// Cube: the k x k x k lattice (smallest k with k^3 >= N) at spacing d. Points are ranked by how
// many of their coordinates are extreme (0 or k-1): corners (3), edges (2), faces (1), inside (0);
// ties by lattice index ix + k*iy + k^2*iz. The first N are taken, e.g. N = 20: 8 corners and the
// 12 edge midpoints of the 3x3x3 lattice.
Eigen::Matrix3Xd cube(int n, double d) {
  int k = 1;
  while (k * k * k < n) ++k;
  struct Site {
    int extreme;
    int index;
    Eigen::Vector3d p;
  };
  std::vector<Site> sites;
  sites.reserve(static_cast<std::size_t>(k) * k * k);
  const double half = 0.5 * (k - 1);
  for (int iz = 0; iz < k; ++iz) {
    for (int iy = 0; iy < k; ++iy) {
      for (int ix = 0; ix < k; ++ix) {
        const auto isExtreme = [k](int i) { return i == 0 || i == k - 1 ? 1 : 0; };
        sites.push_back({isExtreme(ix) + isExtreme(iy) + isExtreme(iz), ix + k * iy + k * k * iz,
                         Eigen::Vector3d(ix - half, iy - half, iz - half) * d});
      }
    }
  }
  std::stable_sort(sites.begin(), sites.end(),
                   [](const Site& a, const Site& b) { return a.extreme > b.extreme; });
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) = sites[static_cast<std::size_t>(i)].p;
  return p;
}

// Heart: a square of side 1 standing on a corner with a half-disc on each upper side; its outline
// has a 90-degree dent at the top and a 90-degree tip at the bottom and no cusp, so no two points
// crowd together. Slot 0 is the dent, then the right half top to bottom (clockwise seen from +z),
// the tip, then the left half bottom to top; the N - 2 others are split between the halves (the
// right one gets the odd one) and spaced evenly in arc length on each. Scaled so the closest pair
// is d apart.
Eigen::Matrix3Xd heart(int n, double d) {
  constexpr double kRadius = 0.5;         // half-disc radius (half the side)
  const double arc_len = kPi * kRadius;   // each half-disc's arc
  const double half_len = arc_len + 1.0;  // dent -> tip along one side
  const double r2 = std::sqrt(0.5);
  const Eigen::Vector2d centre(0.5 * r2, 1.5 * r2);  // centre of the right half-disc
  const Eigen::Vector2d corner(r2, r2);              // right corner of the square
  // Point at arc length sigma in [0, half_len] from the dent down the right side.
  const auto rightSide = [&](double sigma) -> Eigen::Vector2d {
    if (sigma <= arc_len) {
      const double theta = 0.75 * kPi - sigma / kRadius;
      return centre + kRadius * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    }
    return corner - (sigma - arc_len) * Eigen::Vector2d(r2, r2);
  };
  const int right = (n - 1) / 2;  // interior points on the right half
  const int left = n - 2 - right;
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Zero(3, n);
  p.col(0).head<2>() = Eigen::Vector2d(0.0, 2.0 * r2);
  for (int j = 1; j <= right; ++j) p.col(j).head<2>() = rightSide(half_len * j / (right + 1));
  p.col(right + 1).head<2>() = Eigen::Vector2d::Zero();
  for (int j = 1; j <= left; ++j) {
    const Eigen::Vector2d q = rightSide(half_len * (left + 1 - j) / (left + 1));
    p.col(right + 1 + j).head<2>() = Eigen::Vector2d(-q.x(), q.y());
  }
  return scaledToSpacing(p, d);
}

// Cone ("vertebral"): slot 0 is the apex (top); the other N-1 slots lie on K rings below it, ring r
// (1..K) at depth r with radius r tan(30 deg) and a share of points proportional to r (largest
// remainder), K the largest ring count that still gives ring 1 at least 3 points. Odd rings are
// rotated by half a step. Scaled so the closest pair is d apart.
Eigen::Matrix3Xd cone(int n, double d) {
  const int rest = n - 1;
  int rings = 1;
  while (3 * (rings + 1) * (rings + 2) / 2 <= rest) ++rings;
  const double weight_sum = rings * (rings + 1) / 2.0;
  std::vector<int> count(static_cast<std::size_t>(rings));
  std::vector<std::pair<double, int>> remainder;
  int assigned = 0;
  for (int r = 1; r <= rings; ++r) {
    const double share = rest * r / weight_sum;
    count[static_cast<std::size_t>(r - 1)] = static_cast<int>(std::floor(share));
    assigned += count[static_cast<std::size_t>(r - 1)];
    remainder.emplace_back(share - std::floor(share), r - 1);
  }
  std::stable_sort(remainder.begin(), remainder.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (int i = 0; assigned < rest; ++i, ++assigned) {
    ++count[static_cast<std::size_t>(remainder[static_cast<std::size_t>(i)].second)];
  }
  const double tan_half_angle = std::tan(kPi / 6.0);
  Eigen::Matrix3Xd p(3, n);
  p.col(0).setZero();
  int slot = 1;
  for (int r = 1; r <= rings; ++r) {
    const int m = count[static_cast<std::size_t>(r - 1)];
    const double radius = r * tan_half_angle;
    const double offset = (r % 2 == 1) ? kPi / m : 0.0;
    for (int i = 0; i < m; ++i, ++slot) {
      const double a = offset + 2.0 * kPi * i / m;
      p.col(slot) = Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), -r);
    }
  }
  return scaledToSpacing(p, d);
}

// Random: uniform in a cube of side 2 d cbrt(N) (8 d^3 of volume per agent, so dart throwing
// always finishes), rejecting points closer than d to an accepted one. The uniform doubles are
// built from raw mt19937_64 output, so the sequence is the same with every standard library.
Result<Eigen::Matrix3Xd> randomBox(int n, double d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double side = 2.0 * d * std::cbrt(static_cast<double>(n));
  const long max_attempts = 1000L * n + 1000L;
  Eigen::Matrix3Xd p(3, n);
  int accepted = 0;
  for (long attempt = 0; attempt < max_attempts && accepted < n; ++attempt) {
    const Eigen::Vector3d c(side * (uniform() - 0.5), side * (uniform() - 0.5),
                            side * (uniform() - 0.5));
    bool free = true;
    for (int j = 0; j < accepted && free; ++j) free = (p.col(j) - c).squaredNorm() >= d * d;
    if (free) p.col(accepted++) = c;
  }
  if (accepted < n) {
    return specError(FormationShape::kRandom, "could not place " + std::to_string(n) +
                                                  " agents at spacing " + std::to_string(d) + " m");
  }
  return p;
}

// Rectangle: two long edges along x of N/2 agents at spacing d, the edges d apart (y = -d/2 first,
// then y = +d/2, each in increasing x); the short edges are the corner agents. N = 20, d = 1.5 m
// gives the paper's 13.5 m x 1.5 m formation.
Eigen::Matrix3Xd rectangle(int n, double d) {
  const int per_edge = n / 2;
  Eigen::Matrix3Xd p(3, n);
  for (int e = 0; e < 2; ++e) {
    for (int i = 0; i < per_edge; ++i) {
      p.col(e * per_edge + i) = Eigen::Vector3d((i - 0.5 * (per_edge - 1)) * d, (e - 0.5) * d, 0.0);
    }
  }
  return p;
}

// Rocket (120 agents, axis along +x, nose forward): 10 body rings of 8 agents (radius chosen so
// neighbours on a ring are d apart) at x = 0, d, ..., 9d; a nose cone of rings of 7, 5 and 3 agents
// (same chord d) and a tip at x = 10d..13d; four swept fins of 6 agents in the +y, +z, -y, -z
// half-planes at the tail (rows of 3, 2, 1 agents at x = 0, d, 2d, radial steps d from the body).
Eigen::Matrix3Xd rocket(double d) {
  Eigen::Matrix3Xd p(3, 120);
  int slot = 0;
  const auto ringRadius = [d](int m) { return d / (2.0 * std::sin(kPi / m)); };
  const auto addRing = [&](double x, int m, double offset) {
    const double radius = ringRadius(m);
    for (int i = 0; i < m; ++i) {
      const double a = offset + 2.0 * kPi * i / m;
      p.col(slot++) = Eigen::Vector3d(x, radius * std::cos(a), radius * std::sin(a));
    }
  };
  for (int ring = 0; ring < 10; ++ring) addRing(ring * d, 8, 0.0);
  const std::array<int, 3> nose = {7, 5, 3};
  for (std::size_t r = 0; r < nose.size(); ++r) addRing((10.0 + r) * d, nose[r], 0.0);
  p.col(slot++) = Eigen::Vector3d(13.0 * d, 0.0, 0.0);
  const double body = ringRadius(8);
  for (int fin = 0; fin < 4; ++fin) {
    const Eigen::Vector3d dir(0.0, std::cos(fin * kPi / 2.0), std::sin(fin * kPi / 2.0));
    for (int row = 0; row < 3; ++row) {
      for (int step = 1; step <= 3 - row; ++step) {
        p.col(slot++) = Eigen::Vector3d(row * d, 0.0, 0.0) + (body + step * d) * dir;
      }
    }
  }
  return p;
}

Result<Eigen::Matrix3Xd> explicitPoints(const FormationSpec& spec) {
  const Eigen::Matrix3Xd& q = spec.points;
  const int m = static_cast<int>(q.cols());
  if (m < 1) return specError(spec.shape, "points: empty list");
  if (m > kMaxFormationAgents) {
    return specError(spec.shape, "points: at most " + std::to_string(kMaxFormationAgents) +
                                     " allowed, got " + std::to_string(m));
  }
  if (spec.agents != 0 && spec.agents != m) {
    return specError(spec.shape, "agents: " + std::to_string(spec.agents) + " does not match " +
                                     std::to_string(m) + " points");
  }
  for (int i = 0; i < m; ++i) {
    if (!q.col(i).allFinite()) {
      return specError(spec.shape, "points[" + std::to_string(i) + "]: not finite");
    }
  }
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      if ((q.col(i) - q.col(j)).norm() < kDuplicateTolerance) {
        return specError(spec.shape, "points[" + std::to_string(i) + "] and points[" +
                                         std::to_string(j) + "]: duplicated point");
      }
    }
  }
  return centred(q);
}

// Smallest agent count each generated shape accepts.
int minimumAgents(FormationShape shape) {
  switch (shape) {
    case FormationShape::kHeart:
      return 3;
    case FormationShape::kCone:
    case FormationShape::kRectangle:
      return 4;
    case FormationShape::kRocket:
      return 120;
    default:
      return 1;
  }
}

}  // namespace

const char* toString(FormationShape shape) {
  switch (shape) {
    case FormationShape::kCube:
      return "cube";
    case FormationShape::kHeart:
      return "heart";
    case FormationShape::kCone:
      return "cone";
    case FormationShape::kRandom:
      return "random";
    case FormationShape::kRectangle:
      return "rectangle";
    case FormationShape::kRocket:
      return "rocket";
    case FormationShape::kExplicit:
      return "explicit";
  }
  return "unknown";
}

Result<FormationShape> shapeFromName(const std::string& name) {
  for (const FormationShape shape :
       {FormationShape::kCube, FormationShape::kHeart, FormationShape::kCone,
        FormationShape::kRandom, FormationShape::kRectangle, FormationShape::kRocket,
        FormationShape::kExplicit}) {
    if (name == toString(shape)) return shape;
  }
  return Error{"formation shape: unknown name '" + name +
               "' (expected cube, heart, cone, random, rectangle, rocket or explicit)"};
}

Result<Eigen::Matrix3Xd> makeFormation(const FormationSpec& spec) {
  if (spec.shape == FormationShape::kExplicit) return explicitPoints(spec);
  const int n = spec.agents;
  const double d = spec.spacing_m;
  if (!std::isfinite(d) || d <= 0.0 || d > kMaxFormationSpacing) {
    return specError(spec.shape, "spacing_m: must be in (0, " +
                                     std::to_string(static_cast<int>(kMaxFormationSpacing)) +
                                     "] m, got " + std::to_string(d));
  }
  if (n < minimumAgents(spec.shape)) {
    return specError(spec.shape, "agents: need at least " +
                                     std::to_string(minimumAgents(spec.shape)) + ", got " +
                                     std::to_string(n));
  }
  if (n > kMaxFormationAgents) {
    return specError(spec.shape, "agents: at most " + std::to_string(kMaxFormationAgents) +
                                     ", got " + std::to_string(n));
  }
  switch (spec.shape) {
    case FormationShape::kCube:
      return centred(cube(n, d));
    case FormationShape::kHeart:
      return centred(heart(n, d));
    case FormationShape::kCone:
      return centred(cone(n, d));
    case FormationShape::kRandom: {
      Result<Eigen::Matrix3Xd> p = randomBox(n, d, spec.seed);
      if (!p.ok()) return p;
      return centred(std::move(p).value());
    }
    case FormationShape::kRectangle:
      if (n % 2 != 0) {
        return specError(spec.shape, "agents: must be even, got " + std::to_string(n));
      }
      return centred(rectangle(n, d));
    case FormationShape::kRocket:
      if (n != 120) return specError(spec.shape, "agents: must be 120, got " + std::to_string(n));
      return centred(rocket(d));
    case FormationShape::kExplicit:
      break;
  }
  return specError(spec.shape, "unknown shape");
}

double minPairwiseDistance(const Eigen::Matrix3Xd& points) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    for (Eigen::Index j = i + 1; j < points.cols(); ++j) {
      best = std::min(best, (points.col(i) - points.col(j)).squaredNorm());
    }
  }
  return std::sqrt(best);
}

}  // namespace flip::planning
