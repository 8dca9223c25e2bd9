// Seeded random data for tests: every test that draws numbers takes its generator from here, with
// a fixed seed, so a failure reproduces exactly.
#pragma once

#include <Eigen/Core>

#include <random>

namespace flip_test {

inline std::mt19937_64 seededRng(unsigned long long seed) { return std::mt19937_64(seed); }

// Uniform in [lo, hi).
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Eigen::VectorXd randomVector(std::mt19937_64& rng, int n, double lo, double hi) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = uniform(rng, lo, hi);
  return v;
}

// Each coordinate uniform in [-extent, extent).
inline Eigen::Vector3d randomPoint(std::mt19937_64& rng, double extent) {
  return {uniform(rng, -extent, extent), uniform(rng, -extent, extent),
          uniform(rng, -extent, extent)};
}

}  // namespace flip_test
