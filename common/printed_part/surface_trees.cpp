#include "surface_trees.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "closest_point.h"

namespace isolayer::part {

namespace {
constexpr std::int32_t kLeafSize = 4;
}

TriangleHierarchy::TriangleHierarchy(const TriangleMesh& surface, std::int64_t first_index) {
  const Eigen::Index nf = surface.F.rows();
  if (nf == 0) throw std::invalid_argument("TriangleHierarchy: a surface without triangles");
  if (nf >= std::numeric_limits<std::int32_t>::max() / 2) throw std::length_error("TriangleHierarchy: too many triangles");
  std::vector<Eigen::Vector3d> centroid(static_cast<std::size_t>(nf));
  std::vector<Box3> bounds(static_cast<std::size_t>(nf));
  std::vector<std::int32_t> order(static_cast<std::size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) bounds[std::size_t(f)].extend(surface.V.row(surface.F(f, k)).transpose());
    centroid[std::size_t(f)] = bounds[std::size_t(f)].center();
    order[std::size_t(f)] = std::int32_t(f);
  }
  nodes_.reserve(2 * std::size_t(nf) / kLeafSize + 1);
  build(order, 0, std::int32_t(nf), centroid, bounds);
  corners_.reserve(std::size_t(nf));
  index_.reserve(std::size_t(nf));
  for (const std::int32_t f : order) {
    corners_.push_back({surface.V.row(surface.F(f, 0)).transpose(), surface.V.row(surface.F(f, 1)).transpose(),
                        surface.V.row(surface.F(f, 2)).transpose()});
    index_.push_back(first_index + f);
  }
}

// Builds the subtree over order[begin, end) and returns its node index. The split is at the
// median along the longest axis of the centroids' box, ties in position broken by face index,
// so the tree depends on the surface alone.
std::int32_t TriangleHierarchy::build(std::vector<std::int32_t>& order, std::int32_t begin, std::int32_t end,
                                      const std::vector<Eigen::Vector3d>& centroid, const std::vector<Box3>& bounds) {
  const auto at = std::int32_t(nodes_.size());
  nodes_.emplace_back();
  Box3 box, centres;
  for (std::int32_t i = begin; i < end; ++i) {
    box.extend(bounds[std::size_t(order[std::size_t(i)])]);
    centres.extend(centroid[std::size_t(order[std::size_t(i)])]);
  }
  nodes_[std::size_t(at)].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[std::size_t(at)].first = begin;
    nodes_[std::size_t(at)].count = end - begin;
    return at;
  }
  int axis = 0;
  centres.sizes().maxCoeff(&axis);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](std::int32_t a, std::int32_t b) {
    const double ca = centroid[std::size_t(a)][axis], cb = centroid[std::size_t(b)][axis];
    return ca < cb || (ca == cb && a < b);
  });
  const std::int32_t left = build(order, begin, mid, centroid, bounds);
  const std::int32_t right = build(order, mid, end, centroid, bounds);
  nodes_[std::size_t(at)].first = left;
  nodes_[std::size_t(at)].right = right;
  return at;
}

void TriangleHierarchy::improve(const Eigen::Vector3d& p, NearestTriangle& best) const {
  // Depth-first, the nearer child first; a box strictly farther than the best is skipped (an
  // equally far one may hold a triangle of smaller index).
  std::array<std::int32_t, 128> stack;
  int top = 0;
  stack[std::size_t(top++)] = 0;
  while (top > 0) {
    const Node& node = nodes_[std::size_t(stack[std::size_t(--top)])];
    if (node.box.squaredExteriorDistance(p) > best.squared_distance) continue;
    if (node.count > 0) {
      for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
        const auto& t = corners_[std::size_t(i)];
        const Eigen::Vector3d q = closest_on_triangle(p, t[0], t[1], t[2]);
        const double d2 = (p - q).squaredNorm();
        const std::int64_t index = index_[std::size_t(i)];
        // best.index < 0: the first triangle always answers, even when the distance overflows to inf.
        if (best.index < 0 || d2 < best.squared_distance || (d2 == best.squared_distance && index < best.index))
          best = {d2, index, q};
      }
      continue;
    }
    const double dl = nodes_[std::size_t(node.first)].box.squaredExteriorDistance(p);
    const double dr = nodes_[std::size_t(node.right)].box.squaredExteriorDistance(p);
    // The depth is at most log2(faces / 4) + 1 < 64 (median splits), so the stack cannot overflow.
    if (dl <= dr) {
      stack[std::size_t(top++)] = node.right;
      stack[std::size_t(top++)] = node.first;
    } else {
      stack[std::size_t(top++)] = node.first;
      stack[std::size_t(top++)] = node.right;
    }
  }
}

bool TriangleHierarchy::any_within(const Eigen::Vector3d& p, double radius) const {
  if (!(radius > 0)) return false;
  const double r2 = radius * radius;
  std::array<std::int32_t, 128> stack;
  int top = 0;
  stack[std::size_t(top++)] = 0;
  while (top > 0) {
    const Node& node = nodes_[std::size_t(stack[std::size_t(--top)])];
    if (!(node.box.squaredExteriorDistance(p) < r2)) continue;
    if (node.count > 0) {
      for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
        const auto& t = corners_[std::size_t(i)];
        if ((p - closest_on_triangle(p, t[0], t[1], t[2])).squaredNorm() < r2) return true;
      }
      continue;
    }
    stack[std::size_t(top++)] = node.right;  // depth < 64, as in improve()
    stack[std::size_t(top++)] = node.first;
  }
  return false;
}

void SurfaceTrees::add(const TriangleMesh& surface, std::int64_t first_index) {
  if (surface.F.rows() > 0) trees_.emplace_back(surface, first_index);
}

NearestTriangle SurfaceTrees::nearest(const Eigen::Vector3d& p) const {
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(trees_.size());
  for (std::size_t i = 0; i < trees_.size(); ++i) order.emplace_back(trees_[i].box().squaredExteriorDistance(p), i);
  std::sort(order.begin(), order.end());
  NearestTriangle best;
  best.squared_distance = std::numeric_limits<double>::infinity();
  for (const auto& [box_d2, i] : order) {
    if (box_d2 > best.squared_distance) break;
    trees_[i].improve(p, best);
  }
  return best;
}

}  // namespace isolayer::part
