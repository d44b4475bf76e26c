#include "ring_coverage.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace isolayer::path {
namespace {

using Vec3 = Eigen::Vector3d;

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Segments hashed into cubes of side `cell`, so a query looks only at the 27 cubes about it.
class SegmentHash {
 public:
  explicit SegmentHash(double cell) : cell_(cell) {}
  void insert(const Vec3& a, const Vec3& b) {
    const int id = static_cast<int>(segments_.size());
    segments_.push_back({a, b});
    const Eigen::Vector3i lo = cube(a.cwiseMin(b)), hi = cube(a.cwiseMax(b));
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) cells_[key(x, y, z)].push_back(id);
  }
  // The distance from p to the nearest segment in the cubes about p (+inf if none).
  double nearest(const Vec3& p) const {
    double best = std::numeric_limits<double>::infinity();
    const Eigen::Vector3i c = cube(p);
    for (int x = c.x() - 1; x <= c.x() + 1; ++x)
      for (int y = c.y() - 1; y <= c.y() + 1; ++y)
        for (int z = c.z() - 1; z <= c.z() + 1; ++z) {
          const auto it = cells_.find(key(x, y, z));
          if (it == cells_.end()) continue;
          for (int id : it->second) best = std::min(best, segment_distance(p, segments_[id][0], segments_[id][1]));
        }
    return best;
  }

 private:
  Eigen::Vector3i cube(const Vec3& p) const { return (p / cell_).array().floor().cast<int>(); }
  static long long key(int x, int y, int z) {
    return (static_cast<long long>(x) & 0x1fffff) | (static_cast<long long>(y) & 0x1fffff) << 21 |
           (static_cast<long long>(z) & 0x1fffff) << 42;
  }
  double cell_;
  std::vector<std::array<Vec3, 2>> segments_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace

RingCoverage ring_coverage(const TriangleMesh& layer, const std::vector<bool>& on_boundary,
                           const std::vector<Ring>& rings, double limit) {
  if (!(limit > 0)) throw std::invalid_argument("ring_coverage: the limit must be positive");
  if (on_boundary.size() != static_cast<std::size_t>(layer.V.rows()))
    throw std::invalid_argument("ring_coverage: one boundary flag per vertex expected");
  SegmentHash hash(limit);
  for (const Ring& r : rings)
    for (std::size_t i = 0; i < r.points.size(); ++i) hash.insert(r.points[i], r.points[(i + 1) % r.points.size()]);
  for (Eigen::Index f = 0; f < layer.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = layer.F(f, k), b = layer.F(f, (k + 1) % 3);
      if (on_boundary[static_cast<std::size_t>(a)] && on_boundary[static_cast<std::size_t>(b)] && a < b)
        hash.insert(layer.V.row(a).transpose(), layer.V.row(b).transpose());
    }
  RingCoverage c;
  for (Eigen::Index v = 0; v < layer.V.rows(); ++v) {
    if (on_boundary[static_cast<std::size_t>(v)]) continue;
    const double d = hash.nearest(layer.V.row(v).transpose());
    if (c.vertex < 0 || d > c.farthest) {
      c.farthest = d;
      c.vertex = static_cast<int>(v);
    }
  }
  return c;
}

}  // namespace isolayer::path
