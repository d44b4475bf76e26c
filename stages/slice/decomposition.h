#pragma once
// Section 2.3's procedure Curved_Layer_Decomposition: from the base upwards, each next level
// from Eq. 10, its layer built through the contours, fill and harmonic libraries, its true
// minimum thickness measured against everything printed so far (common/printed_part: exact
// per-surface AABB trees, by default alone; with slice.thickness_queries = "grid" an OpenVDB
// grid that grows layer by layer answers first), and the interval rectified by Eq. 11 while
// the thickness is below τ_l or the layer dips into printed material (Fig. 11).
#include <vector>

#include "clip_to_solid.h"
#include "contours.h"
#include "field.h"
#include "fill.h"
#include "flat_levels.h"
#include "printed_part.h"
#include "process_defaults.h"
#include "volume_field.h"

namespace isolayer::slice {

// What makes the layers: the paper's harmonic surfaces spanning the level loops of the
// surface field δ* (Section 2.2), or the level sets of the geodesic distance from the base
// inside the solid (volume_field.h, issue 16).
enum class LayerMethod { Surface, Volume };

struct DecompositionOptions {
  LayerMethod method = LayerMethod::Volume;  // slice.layers
  VolumeFieldOptions volume;  // LayerMethod::Volume
  FlatLevelOptions flat_levels;  // LayerMethod::Volume: a level on each flat top (flat_levels.h)
  contours::LevelChoiceOptions choice;  // Eq. 10
  fill::FillOptions fill;
  double tau_min = process_defaults::tau_min_mm;  // τ_l, mm
  double tau_max = process_defaults::tau_max_mm;  // τ_u, mm: thicker than this needs sub-layer passes (Fig. 18)
  int max_rectifications = 6;
  double outside_tolerance = 0.1;  // mm: layer vertices farther outside the part are clipped
  // Largest share of a layer patch's area that may be cut away (under printed material, or
  // thinner than τ_l where Eq. 11 cannot rectify the level); more is an error.
  double max_trimmed_share = 0.05;
  // The thickness queries (Eq. 11): slice.voxel_mm, whose default "none" is 2 process.tau_min_mm
  // (measured on the bunny: the same thicknesses as τ_l in half the time); slice.band_mm,
  // whose default "none" is 4 process.tau0_mm; slice.thickness_queries = "trees" (no grid).
  part::PrintedPartOptions grid{.voxel_size = 2 * process_defaults::tau_min_mm,
                                .band = 4 * process_defaults::tau0_mm,
                                .use_grid = false};
  // Planar mode (the baseline of Fig. 27): the field is the height and every interval is
  // this, with no Eq. 10 or Eq. 11. 0: curved mode.
  double fixed_interval = 0;
};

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
  // seeds at the base, interior nodes not reached) and the field's top (mm).
  struct VolumeGrid {
    double voxel = 0, top = 0;
    std::size_t inside_nodes = 0, seed_nodes = 0, unreached_nodes = 0;
  } volume;
  std::size_t flat_levels = 0;  // LayerMethod::Volume: levels placed on flat faces of the part (flat_levels.h)
};

// @param field the part, δ* and its base (mm); LayerMethod::Volume uses the part and its base only
// @param solid the part, to clip layers that leave it
// @param options slice_params.h's options_from makes them from the pipeline's sections
// @throw InputError naming the level and patch where more than options.max_trimmed_share of a
// patch would be cut away, or where the decomposition would end below part of the part.
Decomposition decompose(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                        const DecompositionOptions& options);

}  // namespace isolayer::slice
