#pragma once
// The part printed so far, as the slice stage needs it for thickness queries (Section 2.3,
// Eq. 11; Fig. 11) and post for its travels: the base S0 and every layer accepted so far, one
// exact AABB tree per printed surface, and optionally (use_grid) an OpenVDB distance grid that
// grows layer by layer (each new layer adds only its own narrow band), with the index of the
// closest triangle per voxel so that a query near the surface starts from it. Both answer
// with the same exact distance; the pipeline's default is the trees alone
// (slice.thickness_queries = "trees", post.travel_queries = "trees").
#include <Eigen/Core>
#include <memory>

#include "mesh.h"

namespace isolayer::part {

// The kernel's own values, for direct use; the stages set every field from their parameters
// (slice: slice.voxel_mm, default 2 process.tau_min_mm; slice.band_mm, default 4
// process.tau0_mm; slice.thickness_queries; post: post.travel_voxel_mm, post.travel_queries).
struct PrintedPartOptions {
  double voxel_size = 0.15;  // mm: the grid's voxel (use_grid)
  double band = 2.0;         // mm: the grid answers up to this; beyond it a tree search does
  // false: no grid, every query answered by the per-surface AABB trees (the same exact
  // distances; cheaper where only few points are queried per surface, as for HT alone).
  bool use_grid = true;
};

struct Thickness {
  double distance = 0;  // signed: negative where the point lies below (inside) printed material
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  // the supporting point q' (Fig. 14)
  bool beyond_band = false;  // outside the grid's band: answered by the per-surface trees
  bool found = false;        // false only when nothing is printed yet
};

class PrintedPart {
 public:
  // @throw std::invalid_argument when options.voxel_size or options.band is not positive
  explicit PrintedPart(const PrintedPartOptions& options);
  ~PrintedPart();
  PrintedPart(const PrintedPart&) = delete;
  PrintedPart& operator=(const PrintedPart&) = delete;

  // Adds a printed surface: its triangles, and per triangle the unit normal pointing to the
  // side that is not yet printed (towards growth). The grid is updated with this surface's
  // narrow band only, never rebuilt.
  // @throw std::invalid_argument when growth_normals does not hold one normal per face, a face
  //        refers to a vertex the surface lacks, or a vertex or normal is not finite
  // @throw std::length_error when the part outgrows the 32-bit triangle indices
  void add_surface(const TriangleMesh& surface, const Points3& growth_normals);

  // The exact distance to the nearest printed triangle, found through the closest-triangle
  // indices stored in the voxel containing p and its neighbours, or, outside the band, by
  // the per-surface AABB trees; signed by the side of that triangle (negative below it).
  // @throw std::invalid_argument for a non-finite point
  Thickness exact_distance(const Eigen::Vector3d& p) const;

  std::size_t triangle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isolayer::part
