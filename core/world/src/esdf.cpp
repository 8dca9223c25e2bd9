// Signed ESDF: obstacle cells from the octree (plus floor and ceiling), two exact squared EDTs
// (to obstacles for free cells, to free space for obstacle cells), combined into metres.
#include "flip/world/esdf.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace flip::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kFarDistance = 1e3f;  // the value everywhere when a grid has no obstacle at all
constexpr double kOverlapEps = 1e-3;  // overlap tolerance, in cells, for leaf-to-cell marking

bool paramsValid(const EsdfParams& p) {
  if (!p.bounds.valid() || !std::isfinite(p.resolution_m) || p.resolution_m <= 0.0) return false;
  if ((p.bounds.extent().array() <= 0.0).any()) return false;
  if (p.floor_enabled && !std::isfinite(p.floor_z_m)) return false;
  if (p.ceiling_enabled && !std::isfinite(p.ceiling_z_m)) return false;
  return !(p.floor_enabled && p.ceiling_enabled && p.floor_z_m >= p.ceiling_z_m);
}

struct Grid {
  Eigen::Vector3d origin;
  Eigen::Vector3i size;
  double cells = 0.0;  // as a double so absurd sizes do not overflow before the max_cells check
};

// The bounds, extended by whole cells so an enabled floor / ceiling has a layer of cells beyond it.
Grid gridFor(const EsdfParams& p) {
  const double res = p.resolution_m;
  Eigen::Vector3d lo = p.bounds.min;
  Eigen::Vector3d hi = p.bounds.max;
  if (p.floor_enabled && p.floor_z_m - res < lo.z()) {
    lo.z() -= std::ceil((lo.z() - (p.floor_z_m - res)) / res - 1e-9) * res;
  }
  if (p.ceiling_enabled && p.ceiling_z_m + res > hi.z()) {
    hi.z() += std::ceil(((p.ceiling_z_m + res) - hi.z()) / res - 1e-9) * res;
  }
  Grid g;
  g.origin = lo;
  g.cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double n = std::max(2.0, std::ceil((hi[a] - lo[a]) / res - 1e-9));
    g.cells *= n;
    g.size[a] = n < 1e9 ? static_cast<int>(n) : 0;
  }
  return g;
}

struct Workspace {
  std::vector<double> f, out, z;
  std::vector<int> v;
  explicit Workspace(int n) : f(n), out(n), z(n + 1), v(n) {}
};

// One separable pass of the squared EDT along `axis`, in place.
void transformAxis(std::vector<float>& grid, const Eigen::Vector3i& size, int axis, Workspace& ws) {
  using Index = std::size_t;
  const Index strides[3] = {1, Index(size.x()), Index(size.x()) * Index(size.y())};
  const Index stride = strides[axis];
  const int n = size[axis];
  const int a1 = (axis + 1) % 3;
  const int a2 = (axis + 2) % 3;
  for (int l2 = 0; l2 < size[a2]; ++l2) {
    for (int l1 = 0; l1 < size[a1]; ++l1) {
      const Index base = strides[a1] * Index(l1) + strides[a2] * Index(l2);
      bool any_site = false;
      for (int q = 0; q < n; ++q) {
        ws.f[q] = grid[base + stride * Index(q)];
        any_site = any_site || std::isfinite(ws.f[q]);
      }
      if (!any_site) continue;
      squaredDistanceTransform1d(ws.f.data(), n, ws.out.data(), ws.v.data(), ws.z.data());
      for (int q = 0; q < n; ++q) {
        grid[base + stride * Index(q)] = static_cast<float>(ws.out[q]);
      }
    }
  }
}

void squaredEdt(std::vector<float>& grid, const Eigen::Vector3i& size) {
  Workspace ws(size.maxCoeff());
  for (int axis = 0; axis < 3; ++axis) transformAxis(grid, size, axis, ws);
}

// Sets grid cells overlapping occupied leaves to 0 (the EDT's sites).
void markLeaves(const octomap::OcTree& tree, const Grid& g, double res, std::vector<float>& grid) {
  const Eigen::Vector3d grid_max = g.origin + g.size.cast<double>() * res;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const double half = 0.5 * it.getSize();
    const Eigen::Vector3d lo = c.array() - half;
    const Eigen::Vector3d hi = c.array() + half;
    if ((hi.array() <= g.origin.array()).any() || (lo.array() >= grid_max.array()).any()) continue;
    Eigen::Vector3i first, last;
    for (int a = 0; a < 3; ++a) {
      const double lo_cells = (lo[a] - g.origin[a]) / res;
      const double hi_cells = (hi[a] - g.origin[a]) / res;
      first[a] = std::max(0, static_cast<int>(std::floor(lo_cells - 1.0 + kOverlapEps)) + 1);
      last[a] = std::min(g.size[a] - 1, static_cast<int>(std::ceil(hi_cells - kOverlapEps)) - 1);
    }
    const std::size_t nx = static_cast<std::size_t>(g.size.x());
    const std::size_t ny = static_cast<std::size_t>(g.size.y());
    for (int k = first.z(); k <= last.z(); ++k) {
      for (int j = first.y(); j <= last.y(); ++j) {
        const std::size_t row = nx * (std::size_t(j) + ny * std::size_t(k));
        std::fill(grid.begin() + std::ptrdiff_t(row) + first.x(),
                  grid.begin() + std::ptrdiff_t(row) + last.x() + 1, 0.0f);
      }
    }
  }
}

// Floor and ceiling: whole layers of cells whose centres lie beyond the plane.
void markPlanes(const EsdfParams& p, const Grid& g, std::vector<float>& grid) {
  const std::size_t layer = std::size_t(g.size.x()) * std::size_t(g.size.y());
  for (int k = 0; k < g.size.z(); ++k) {
    const double z = g.origin.z() + (k + 0.5) * p.resolution_m;
    const bool below = p.floor_enabled && z < p.floor_z_m;
    const bool above = p.ceiling_enabled && z > p.ceiling_z_m;
    if (below || above) {
      std::fill_n(grid.begin() + std::ptrdiff_t(layer * std::size_t(k)), layer, 0.0f);
    }
  }
}

}  // namespace

const char* toString(EsdfStatus status) {
  switch (status) {
    case EsdfStatus::kOk:
      return "ok";
    case EsdfStatus::kInvalidParams:
      return "invalid_params";
    case EsdfStatus::kTooLarge:
      return "too_large";
  }
  return "unknown";
}

void squaredDistanceTransform1d(const double* f, int n, double* out, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    // Intersection of parabola q with the rightmost one kept; drop those it hides. z[0] is
    // -infinity, so the loop stops at k = 0 at the latest.
    double s = 0.0;
    while (true) {
      const int r = v[k];
      s = ((f[q] + double(q) * q) - (f[r] + double(r) * r)) / (2.0 * (q - r));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(out, out + n, kInf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    out[q] = d * d + f[v[k]];
  }
}

EsdfBuild EsdfMap::build(const octomap::OcTree& tree, const EsdfParams& params) {
  EsdfBuild result;
  if (!paramsValid(params)) return result;
  const Grid g = gridFor(params);
  if (g.cells > static_cast<double>(params.max_cells) || (g.size.array() <= 0).any()) {
    result.status = EsdfStatus::kTooLarge;
    return result;
  }
  const double res = params.resolution_m;
  const std::size_t count = static_cast<std::size_t>(g.cells);

  // Squared distance (cells^2) from every cell to the nearest obstacle cell.
  std::vector<float> values(count, std::numeric_limits<float>::infinity());
  markLeaves(tree, g, res, values);
  markPlanes(params, g, values);
  {
    // Squared distance from every obstacle cell to the nearest free cell.
    std::vector<float> inside(count);
    std::size_t occupied = 0;
    for (std::size_t c = 0; c < count; ++c) {
      const bool obstacle = values[c] == 0.0f;
      inside[c] = obstacle ? std::numeric_limits<float>::infinity() : 0.0f;
      occupied += obstacle ? 1 : 0;
    }
    result.occupied_cells = occupied;
    squaredEdt(values, g.size);
    squaredEdt(inside, g.size);
    const float half = static_cast<float>(0.5 * res);
    const float scale = static_cast<float>(res);
    for (std::size_t c = 0; c < count; ++c) {
      if (values[c] > 0.0f) {
        values[c] = std::isfinite(values[c]) ? std::sqrt(values[c]) * scale - half : kFarDistance;
      } else {
        values[c] = std::isfinite(inside[c]) ? half - std::sqrt(inside[c]) * scale : -kFarDistance;
      }
    }
  }

  auto map = std::unique_ptr<EsdfMap>(new EsdfMap());
  map->origin_ = g.origin;
  map->size_ = g.size;
  map->resolution_ = res;
  map->owned_ = std::move(values);
  map->values_ = map->owned_.data();
  map->cell_count_ = map->owned_.size();
  result.map = std::move(map);
  result.status = EsdfStatus::kOk;
  return result;
}

double EsdfMap::distance(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const {
  if (!p.allFinite() || cell_count_ == 0) {
    if (grad != nullptr) grad->setZero();
    return std::numeric_limits<double>::quiet_NaN();
  }
  // Continuous cell coordinates: cell centres sit at integers.
  const Eigen::Vector3d u = (p - origin_) / resolution_ - Eigen::Vector3d::Constant(0.5);
  int i0[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double ua = std::clamp(u[a], 0.0, static_cast<double>(size_[a] - 1));
    i0[a] = std::min(static_cast<int>(ua), size_[a] - 2);
    t[a] = ua - i0[a];
  }
  double c[2][2][2];
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      const std::size_t row = index(i0[0], i0[1] + dy, i0[2] + dz);
      c[0][dy][dz] = values_[row];
      c[1][dy][dz] = values_[row + 1];
    }
  }
  const double tx = t[0], ty = t[1], tz = t[2];
  // Interpolate along x, then y, then z.
  double cx[2][2];
  for (int dy = 0; dy < 2; ++dy) {
    for (int dz = 0; dz < 2; ++dz) cx[dy][dz] = c[0][dy][dz] + tx * (c[1][dy][dz] - c[0][dy][dz]);
  }
  const double cxy0 = cx[0][0] + ty * (cx[1][0] - cx[0][0]);
  const double cxy1 = cx[0][1] + ty * (cx[1][1] - cx[0][1]);
  const double value = cxy0 + tz * (cxy1 - cxy0);
  if (grad != nullptr) {
    double gx = 0.0;
    for (int dy = 0; dy < 2; ++dy) {
      for (int dz = 0; dz < 2; ++dz) {
        const double w = (dy ? ty : 1.0 - ty) * (dz ? tz : 1.0 - tz);
        gx += w * (c[1][dy][dz] - c[0][dy][dz]);
      }
    }
    const double gy = (1.0 - tz) * (cx[1][0] - cx[0][0]) + tz * (cx[1][1] - cx[0][1]);
    const double gz = cxy1 - cxy0;
    *grad = Eigen::Vector3d(gx, gy, gz) / resolution_;
  }
  return value;
}

namespace {

// The byte form: magic, version, then size (3 x int32), origin (3 x double), resolution (double),
// then the values (float), all in this machine's byte order (the file never leaves the host).
constexpr char kMagic[8] = {'F', 'L', 'I', 'P', 'E', 'S', 'D', 'F'};
constexpr uint32_t kVersion = 1;
struct Header {
  char magic[8];
  uint32_t version;
  int32_t size[3];
  double origin[3];
  double resolution;
};

}  // namespace

std::vector<uint8_t> EsdfMap::toBytes() const {
  Header h{};
  std::copy(std::begin(kMagic), std::end(kMagic), h.magic);
  h.version = kVersion;
  for (int a = 0; a < 3; ++a) {
    h.size[a] = size_[a];
    h.origin[a] = origin_[a];
  }
  h.resolution = resolution_;
  std::vector<uint8_t> bytes(sizeof(Header) + cell_count_ * sizeof(float));
  std::memcpy(bytes.data(), &h, sizeof(Header));
  std::memcpy(bytes.data() + sizeof(Header), values_, cell_count_ * sizeof(float));
  return bytes;
}

Result<std::unique_ptr<EsdfMap>> EsdfMap::fromBytes(const uint8_t* data, std::size_t size,
                                                    std::shared_ptr<const void> owner) {
  if (data == nullptr || size < sizeof(Header)) return Error{"ESDF bytes: shorter than a header"};
  Header h{};
  std::memcpy(&h, data, sizeof(Header));
  if (!std::equal(std::begin(kMagic), std::end(kMagic), h.magic) || h.version != kVersion) {
    return Error{"ESDF bytes: not an ESDF of this version"};
  }
  uint64_t cells = 1;
  for (int32_t n : h.size) {
    if (n < 2 || n > (1 << 20)) return Error{"ESDF bytes: a grid side out of range"};
    cells *= static_cast<uint64_t>(n);
  }
  if (!(h.resolution > 0.0) || cells != (size - sizeof(Header)) / sizeof(float) ||
      (size - sizeof(Header)) % sizeof(float) != 0 ||
      reinterpret_cast<uintptr_t>(data + sizeof(Header)) % alignof(float) != 0) {
    return Error{"ESDF bytes: the values do not match the header"};
  }
  auto map = std::unique_ptr<EsdfMap>(new EsdfMap());
  map->size_ = Eigen::Vector3i(h.size[0], h.size[1], h.size[2]);
  map->origin_ = Eigen::Vector3d(h.origin[0], h.origin[1], h.origin[2]);
  map->resolution_ = h.resolution;
  map->viewed_ = std::move(owner);
  map->values_ = reinterpret_cast<const float*>(data + sizeof(Header));
  map->cell_count_ = static_cast<std::size_t>(cells);
  return map;
}

}  // namespace flip::world
