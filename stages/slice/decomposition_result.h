#pragma once
// What Curved_Layer_Decomposition (decomposition.h) makes and slice.h5 holds (schemas/slice.json):
// the final layer patches with their thickness, supporting points, sub-layer passes and HT
// ratios, the levels, and the figures of the report. Value types with no algorithm behind
// them, so that slice_io links only common/.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "mesh.h"

namespace isolayer::slice {

// What makes the layers: the paper's harmonic surfaces spanning the level loops of the
// surface field δ* (Section 2.2), or the level sets of the geodesic distance from the base
// inside the solid (volume_field.h, issue 16).
enum class LayerMethod { Surface, Volume };

struct LayerPatch {
  int order = 0;        // print order position; patches of one level share it (Step 3)
  double delta = 0;     // the level
  Eigen::Vector3d growth = Eigen::Vector3d::UnitZ();  // d_p of the patch
  TriangleMesh mesh;
  std::vector<bool> on_boundary;
  Eigen::VectorXd thickness;   // per vertex: signed distance to what was printed before
  Points3 support;             // per vertex: its supporting point q', the closest printed point (Fig. 14)
  std::vector<int> passes;     // per vertex: ceil(τ / τ_u) where τ > τ_u, else 1
  Eigen::VectorXd ht;          // per boundary vertex, in mesh order: δ_H / mean thickness (Eq. 1)
  bool clipped = false;
  // The faces' normals point to the growth side already (volume layers, whose patches can
  // curve round by more than a right angle, so that no single d_p tells the sides apart).
  bool oriented = false;
};

struct LevelRecord {
  double delta = 0, interval = 0, min_thickness = 0;
  int rectifications = 0;  // Eq. 11 rebuilds this level took
  bool intersected = false;  // the first build dipped into printed material
};

struct Decomposition {
  std::vector<LayerPatch> patches;
  std::vector<LevelRecord> levels;
  std::size_t intersections = 0;  // final layers with a vertex below printed material
  // Layers that still dipped into printed material after Eq. 11 (rebuilds exhausted, or the
  // top reached): the faces inside were cut away, since that material is printed already;
  // and where Eq. 11 gave up (a thicker interval overshoots τ_u everywhere) the faces thinner
  // than τ_l, which the next level prints. At most max_trimmed_share of a patch's area.
  std::size_t trimmed_patches = 0;
  std::size_t trimmed_faces = 0;
  std::size_t dropped_top_levels = 0;  // a last level thinner than τ_l everywhere, not kept
  // Where Eq. 11 gave up on a level (a thicker interval overshoots τ_u everywhere): faces
  // thinner than τ_l cut away and left to the next level, whole patches among them, and
  // levels of which nothing was left.
  std::size_t thin_faces_left = 0, thin_patches_left = 0, empty_levels = 0;
  // Vertices thicker than τ_u whose sub-layer pass points would leave the part (Fig. 18).
  std::size_t passes_outside = 0;
  // How far the final layers' vertices lie outside the part (mm; 0 inside): the largest, the
  // 99th percentile, where the largest is, and how many lie farther out than
  // options.outside_tolerance.
  struct Outside {
    double max = 0, p99 = 0;
    Eigen::Vector3d worst = Eigen::Vector3d::Zero();
    std::size_t beyond_tolerance = 0;
  } outside;
  LayerMethod method = LayerMethod::Surface;
  // LayerMethod::Volume: the grid of the volume field (voxel in mm, nodes inside the part,
  // seeds at the base, interior nodes not reached), the field's top (mm) and its rise λ
  // (volume_field.h, dimensionless).
  struct VolumeGrid {
    double voxel = 0, top = 0, rise = 0;
    std::size_t inside_nodes = 0, seed_nodes = 0, unreached_nodes = 0;
  } volume;
  std::size_t flat_levels = 0;  // LayerMethod::Volume: levels placed on flat faces of the part (flat_levels.h)
  // LayerMethod::Volume: the part's vertices left more than τ_u from everything printed because
  // they lie in a feature thinner than the volume field's voxel, itself narrower than a bead
  // (a horn's tip): no bead can lay them. Counted, the farthest named, said as a warning.
  struct TooThin {
    std::size_t vertices = 0;
    double max_distance = 0;  // mm from everything printed
    Eigen::Vector3d worst = Eigen::Vector3d::Zero();
  } too_thin;
};

}  // namespace isolayer::slice
