#pragma once
// Exact nearest-triangle search over the surfaces of the printed part, for the queries that
// fall outside the distance grid's narrow band (PrintedPart), or for all of them when there
// is no grid. One bounding-volume hierarchy per added surface, built once when the surface
// is added and never rebuilt; a query visits the surfaces in order of their bounding boxes'
// distance, each search pruned by the nearest distance found so far over all of them, and
// stops when no box can hold anything nearer.
//
// The hierarchy is ours rather than CGAL's AABB tree: the answers go through the same
// point-triangle arithmetic as the grid's (closest_point.h), so grid and trees agree to the
// last bit, and ties go to the smaller triangle index everywhere.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "mesh.h"

namespace isolayer::part {

struct NearestTriangle {
  double squared_distance = 0;
  std::int64_t index = -1;  // global triangle index: first_index of its surface + local face
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

using Box3 = Eigen::AlignedBox3d;  // empty when default-constructed

// A bounding-volume hierarchy over one surface's triangles (median splits along the longest
// axis of the centroids, up to 4 triangles per leaf).
class TriangleHierarchy {
 public:
  // @throw std::invalid_argument for a surface without triangles
  // @throw std::length_error beyond 2^30 triangles
  TriangleHierarchy(const TriangleMesh& surface, std::int64_t first_index);
  const Box3& box() const { return nodes_.front().box; }
  // Replaces `best` by a nearer triangle of this surface (at equal distance, by one of smaller
  // index), searching only where something nearer than `best` can be.
  void improve(const Eigen::Vector3d& p, NearestTriangle& best) const;
  // Whether some triangle of this surface lies strictly closer than `radius` to p: a bounded
  // query (boxes beyond the radius are never opened, the search stops at the first triangle
  // found), for clearance tests that need a yes or no rather than the nearest triangle.
  // @param radius mm; nothing is within a radius <= 0
  bool any_within(const Eigen::Vector3d& p, double radius) const;

 private:
  struct Node {
    Box3 box;
    std::int32_t first = 0;  // leaf: first triangle in `corners_`; inner: index of the left child
    std::int32_t count = 0;  // leaf: its triangles; inner: 0 (the right child follows the left subtree)
    std::int32_t right = 0;  // inner: index of the right child
  };
  std::int32_t build(std::vector<std::int32_t>& order, std::int32_t begin, std::int32_t end,
                     const std::vector<Eigen::Vector3d>& centroid, const std::vector<Box3>& bounds);
  std::vector<Node> nodes_;
  std::vector<std::array<Eigen::Vector3d, 3>> corners_;  // in leaf order
  std::vector<std::int64_t> index_;                      // global index, in leaf order
};

class SurfaceTrees {
 public:
  void add(const TriangleMesh& surface, std::int64_t first_index);
  bool empty() const { return trees_.empty(); }
  // The nearest triangle over every surface added; index -1 when there is none.
  NearestTriangle nearest(const Eigen::Vector3d& p) const;

 private:
  std::vector<TriangleHierarchy> trees_;
};

}  // namespace isolayer::part
