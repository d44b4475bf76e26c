#pragma once
// The layers of the volume field (issue 16): the level set u = δ of the interior geodesic
// distance (volume_field.h), clipped to the part and split into its connected patches,
// remeshed to the layer edge length.
//
// Extraction is marching tetrahedra over the cubes of a lattice of every `stride`-th grid node
// (each cube cut into the six tetrahedra around its main diagonal, the same in every cube, so
// neighbouring cubes agree on their shared faces and the surface is closed wherever the field
// is known). The field is the grid's piecewise-linear interpolant over the same six tetrahedra
// of every voxel; a coarse cube's tetrahedra are the voxels' scaled by `stride`, so each of
// their edges runs along voxel tetrahedron edges through grid nodes, and a level's vertex on
// it is placed where the piecewise-linear field crosses δ (the first crossing from the edge's
// lower-numbered end): on the fine level set, whatever the stride. A stride of about the layer
// edge length over the voxel extracts the layer at the size it is remeshed to, instead of
// voxel-sized triangles that the remesher would collapse (on the bunny: 9 times fewer
// triangles and 0.6 s per level less). The part's signed distance is interpolated at the
// vertices the same way, and each triangle is cut where it changes sign, the cut refined on
// the trilinear signed distance along the triangle's edge, keeping the part inside the solid:
// the layer's boundary lies on the part's surface to interpolation accuracy. Faces are
// oriented so that their normals point up the field (towards what is not yet printed).
#include <cstdint>
#include <vector>

#include "mesh.h"
#include "volume_field.h"

namespace isolayer::slice {

// The cubes of a volume field grouped by the range of u over their corners, so that a level
// visits only the cubes it crosses.
class LevelCubes {
 public:
  // @param stride cubes of every stride-th node along each axis (1: the voxels)
  explicit LevelCubes(const VolumeField& field, int stride = 1);
  const VolumeField& field() const { return field_; }
  int stride() const { return stride_; }
  // Cubes (by their lowest node) whose corner values are all known and span δ (some below,
  // some at or above).
  std::vector<std::int64_t> crossing(double delta) const;
  // The largest u over the nodes inside the part.
  double max_inside() const { return max_inside_; }

 private:
  const VolumeField& field_;
  int stride_ = 1;
  double bucket_ = 0;
  std::vector<std::int64_t> offsets_, cubes_;  // CSR: per bucket of width bucket_, the cubes whose range meets it
  double max_inside_ = 0;
};

// The level set u = δ inside the part, unremeshed: voxel-sized triangles, oriented up the field.
// @param delta the level (mm), above the lowest nodes (half a voxel above the base)
TriangleMesh clipped_level_set(const LevelCubes& cubes, double delta);

// The connected patches of a level (faces joined by shared edges), in order of their first face.
std::vector<TriangleMesh> connected_patches(const TriangleMesh& mesh);

// A patch remeshed isotropically (CGAL) to `edge` (mm); its border stays on the border
// polyline it had, the orientation is kept.
// @throw std::runtime_error where the patch is not a manifold surface (a bug of extraction)
TriangleMesh remeshed_patch(const TriangleMesh& patch, double edge);

}  // namespace isolayer::slice
