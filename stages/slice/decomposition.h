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
#include "decomposition_result.h"
#include "field.h"
#include "fill.h"
#include "flat_levels.h"
#include "printed_part.h"
#include "process_defaults.h"
#include "volume_field.h"

namespace isolayer::slice {

struct DecompositionOptions {
  LayerMethod method = LayerMethod::Volume;  // slice.layers
  VolumeFieldOptions volume;  // LayerMethod::Volume
  FlatLevelOptions flat_levels;  // LayerMethod::Volume: a level on each flat top (flat_levels.h)
  contours::LevelChoiceOptions choice;  // Eq. 10
  fill::FillOptions fill;
  double tau_min = process_defaults::tau_min_mm;  // τ_l, mm
  double tau_max = process_defaults::tau_max_mm;  // τ_u, mm: thicker than this needs sub-layer passes (Fig. 18)
  double bead_width = process_defaults::step_over_mm;  // s_d, mm: a feature narrower than a voxel of this is below the bead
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

// @param field the part, δ* and its base (mm); LayerMethod::Volume uses the part and its base only
// @param solid the part, to clip layers that leave it
// @param options slice_params.h's options_from makes them from the pipeline's sections
// @throw InputError naming the level and patch where more than options.max_trimmed_share of a
// patch would be cut away, or where the decomposition would end below part of the part.
Decomposition decompose(const field::FieldResult& field, const harmonic::SolidClipper& solid,
                        const DecompositionOptions& options);

}  // namespace isolayer::slice
