#pragma once
// Exact nearest-triangle search over the surfaces of the printed part, for the queries that
// fall outside the distance grid's narrow band (PrintedPart). One CGAL AABB tree per added
// surface, built once when the surface is added and never rebuilt; a query visits the trees
// in order of their bounding boxes' distance and stops when no box can hold anything closer.
// Kept apart from printed_part.cpp so that CGAL and OpenVDB headers never meet.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "mesh.h"

namespace isolayer::slice {

struct NearestTriangle {
  double squared_distance = 0;
  std::int64_t index = -1;  // global triangle index: first_index of its surface + local face
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

class SurfaceTrees {
 public:
  SurfaceTrees();
  ~SurfaceTrees();
  SurfaceTrees(const SurfaceTrees&) = delete;
  SurfaceTrees& operator=(const SurfaceTrees&) = delete;

  void add(const TriangleMesh& surface, std::int64_t first_index);
  bool empty() const;
  // The nearest triangle over every surface added; index -1 when there is none.
  NearestTriangle nearest(const Eigen::Vector3d& p) const;

 private:
  struct Tree;
  std::vector<std::unique_ptr<Tree>> trees_;
};

}  // namespace isolayer::slice
