#include "surface_trees.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <limits>

namespace isolayer::slice {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// Squared distance from p to an axis-aligned box (0 inside).
double squared_distance(const Eigen::Vector3d& p, const CGAL::Bbox_3& b) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({b.min(k) - p[k], 0.0, p[k] - b.max(k)});
    d2 += d * d;
  }
  return d2;
}
}  // namespace

struct SurfaceTrees::Tree {
  std::vector<Triangle> triangles;
  std::int64_t first_index = 0;
  CGAL::Bbox_3 box;
  ::isolayer::slice::Tree tree;
};

SurfaceTrees::SurfaceTrees() = default;
SurfaceTrees::~SurfaceTrees() = default;

void SurfaceTrees::add(const TriangleMesh& surface, std::int64_t first_index) {
  if (surface.F.rows() == 0) return;
  auto t = std::make_unique<Tree>();
  t->first_index = first_index;
  t->triangles.reserve(std::size_t(surface.F.rows()));
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    t->triangles.emplace_back(point(surface.V.row(surface.F(f, 0)).transpose()),
                              point(surface.V.row(surface.F(f, 1)).transpose()),
                              point(surface.V.row(surface.F(f, 2)).transpose()));
  t->tree.insert(t->triangles.cbegin(), t->triangles.cend());
  t->tree.build();
  t->tree.accelerate_distance_queries();
  t->box = t->tree.bbox();
  trees_.push_back(std::move(t));
}

bool SurfaceTrees::empty() const { return trees_.empty(); }

NearestTriangle SurfaceTrees::nearest(const Eigen::Vector3d& p) const {
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(trees_.size());
  for (std::size_t i = 0; i < trees_.size(); ++i) order.emplace_back(squared_distance(p, trees_[i]->box), i);
  std::sort(order.begin(), order.end());
  NearestTriangle best;
  best.squared_distance = std::numeric_limits<double>::infinity();
  const Kernel::Point_3 q = point(p);
  for (const auto& [box_d2, i] : order) {
    if (box_d2 > best.squared_distance) break;
    const Tree& t = *trees_[i];
    const auto [c, primitive] = t.tree.closest_point_and_primitive(q);
    const Eigen::Vector3d closest(c.x(), c.y(), c.z());
    const double d2 = (closest - p).squaredNorm();
    const std::int64_t index = t.first_index + std::int64_t(primitive - t.triangles.cbegin());
    // best.index < 0: the first tree always answers, even when the distance overflows to inf.
    if (best.index < 0 || d2 < best.squared_distance || (d2 == best.squared_distance && index < best.index))
      best = {d2, index, closest};
  }
  return best;
}

}  // namespace isolayer::slice
