#pragma once
// Keeping layers inside the part. A harmonic cap can leave the solid (a cup: the contour on
// the outer wall spans the hollow inside); such layers are clipped to the solid.
#include <memory>
#include <vector>

#include "mesh.h"

namespace isolayer::harmonic {

class SolidClipper {
 public:
  // Builds the part's search structures once; the queries below may run in parallel.
  explicit SolidClipper(const TriangleMesh& part);
  ~SolidClipper();
  SolidClipper(const SolidClipper&) = delete;
  SolidClipper& operator=(const SolidClipper&) = delete;

  // Interior vertices (not `on_boundary`: those lie on the contour by construction) of the
  // layer outside the part by more than `tolerance` (mm).
  std::size_t outside_vertices(const TriangleMesh& layer, const std::vector<bool>& on_boundary, double tolerance) const;
  // The faces of the layer inside the part (within `tolerance`): the cut runs along the
  // layer's own edges.
  TriangleMesh clipped(const TriangleMesh& layer, double tolerance) const;
  // Whether a point lies outside the part by more than `tolerance`.
  bool outside(const Eigen::RowVector3d& p, double tolerance) const;
  // How far a point lies outside the part (mm): its distance to the surface where it is
  // outside, 0 inside or on it.
  double distance_outside(const Eigen::RowVector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isolayer::harmonic
