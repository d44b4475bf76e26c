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

// The level's connected pieces, each taken from the coarse lattice `cubes` where it is
// faithful to the voxels' level set, else from `voxels`. Pieces of the two level sets are
// grouped where a coarse vertex lies in or next to a voxel holding a fine vertex; a group's
// coarse pieces are kept when they are as many as the fine ones, their borders lie within
// `shortfall` of the fine pieces' borders and the fine borders within `shortfall` of theirs
// (vertices, and points half a voxel apart along the coarse edges), and their borders lie
// no farther than `tolerance` outside the part (the interpolated signed distance); else the
// group's fine pieces replace them. The coarse lattice steps over what is thinner
// than its cubes: on the twisted 0.6 mm fins (tests/data/remesh/twist_fins.off) whole
// stretches of fin were missing from the coarse pieces, and the cow's horn tips in its last
// levels (fine pieces with no coarse piece near are taken as they are). A shortfall of a
// voxel accepts the coarse cubes' chamfers of a part's vertical edges (up to 0.5 mm at a
// right angle, at stride 3 and 0.3 mm voxels), which would otherwise send every level of a
// box to the voxels' level set, at three times the slice time on tests/data/remesh/fin.off.
// @param tolerance, shortfall mm: as above
// @note cubes and voxels are of the same field; voxels has stride 1
std::vector<TriangleMesh> level_pieces(const LevelCubes& cubes, const LevelCubes& voxels, double delta, double tolerance,
                                       double shortfall);

// The corners of a mesh's border: per vertex, whether Douglas-Peucker simplification of the
// border polylines at `tolerance` (mm) keeps it. The polylines run between border vertices
// on other than two border edges (bow ties, which clipping can leave: corners too); a closed
// loop is split at its smallest vertex and the vertex farthest from it (both corners).
std::vector<bool> border_corners(const TriangleMesh& mesh, double tolerance);

// A patch remeshed isotropically (CGAL) to `edge` (mm); its border stays on the border
// polyline it had, the orientation is kept, and the border's corners (border_corners at
// `tolerance`, mm) stay where they are, so that the border stays within about `tolerance`
// of where it was.
// Collapsed freely, the corners of a 0.8 mm fin's layer went, and the layer ended up to
// 0.6 mm short of the fin's ends (x -11.6 .. 11.4 of -12 .. 12).
// @throw std::runtime_error where the patch is not a manifold surface (a bug of extraction)
TriangleMesh remeshed_patch(const TriangleMesh& patch, double edge, double tolerance);

}  // namespace isolayer::slice
