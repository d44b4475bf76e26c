#pragma once
// The [slice] parameters: their keys, units, ranges and defaults (the one home of each
// default; DecompositionOptions' in-class values are tested against them), and the options
// the decomposition takes from them and from the sections it shares with earlier stages.
#include <vector>

#include "decomposition.h"
#include "params.h"

namespace isolayer::slice {

std::vector<ParamSpec> param_specs();

// @param slice    the resolved [slice] section (slice.planar_baseline is the stage's, not the
//                 decomposition's, and is read by its main)
// @param process  the resolved [process] section: τ0, τ_l, τ_u, and the "none" defaults
//                 slice.voxel_mm = 2 τ_l, slice.band_mm = 4 τ0, slice.volume_voxel_mm = τ_l
// @param contours the resolved [contours] section (Eq. 10's search)
// @param fill     the resolved [fill] section (the layer meshes Eq. 11 rebuilds)
// @param harmonic the resolved [harmonic] section (the clipping tolerance)
// @throw InputError where a voxel is not positive or slice.band_mm is not more than two voxels
DecompositionOptions options_from(const Params& slice, const Params& process, const Params& contours,
                                  const Params& fill, const Params& harmonic);

}  // namespace isolayer::slice
