// Desired formation shapes (FLIP paper section V): cube, flat heart, cone, seeded random 3D, the
// elongated 13.5 m x 1.5 m rectangle, a 120-agent rocket, and explicit point lists.
#pragma once

#include "flip/common/result.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace flip::planning {

enum class FormationShape {
  kCube,       // near-cubic lattice, corners first, then edges, faces, inside; any N >= 1
  kHeart,      // planar heart outline (z = 0), points evenly spaced in arc length; N >= 3
  kCone,       // "vertebral" shape: apex plus staggered rings on a cone's surface; N >= 4
  kRandom,     // uniform in a cube-shaped box with a minimum pairwise spacing, seeded; any N >= 1
  kRectangle,  // elongated rectangle: two long edges of N/2 agents; even N >= 4 (paper: N = 20)
  kRocket,     // nose cone, cylindrical body and four fins along +x; N = 120 only
  kExplicit,   // the given point list
};
// Scenario-file name: "cube", "heart", "cone", "random", "rectangle", "rocket", "explicit".
const char* toString(FormationShape shape);
// Inverse of toString (exact, lower case); the error lists the accepted names.
Result<FormationShape> shapeFromName(const std::string& name);

struct FormationSpec {
  FormationShape shape = FormationShape::kCube;
  // Number of agents (slots). For kExplicit, 0 means "as many as points", otherwise it must equal
  // points.cols(). Capped at kMaxFormationAgents.
  int agents = 20;
  // Smallest distance between two agents, m. Every generated shape has its closest pair exactly
  // this far apart (kRandom: at least this far). Raise it for larger vehicles or looser control.
  double spacing_m = 1.5;
  // Seed of kRandom only: the same seed and N give the same points on every platform.
  std::uint64_t seed = 0;
  // kExplicit only: one column per slot, metres. Must be finite with no two points closer than
  // kDuplicateTolerance; they are re-centred like every other shape.
  Eigen::Matrix3Xd points;
};

inline constexpr int kMaxFormationAgents = 10000;
inline constexpr double kMaxFormationSpacing = 1000.0;  // m
inline constexpr double kDuplicateTolerance = 1e-6;     // m: closer explicit points are duplicates

// Desired positions, one column per slot, metres, z up, centroid at the origin. The slot order is
// the shape's construction order (documented per shape in formations.cpp). Errors name the shape
// and the field: "formation(heart): agents: need at least 3, got 2".
Result<Eigen::Matrix3Xd> makeFormation(const FormationSpec& spec);

// Smallest distance between two columns (+infinity for fewer than two). O(N^2).
double minPairwiseDistance(const Eigen::Matrix3Xd& points);

}  // namespace flip::planning
