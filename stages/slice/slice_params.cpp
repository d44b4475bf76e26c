#include "slice_params.h"

#include "contours_params.h"
#include "error.h"
#include "fill_params.h"

namespace isolayer::slice {

std::vector<ParamSpec> param_specs() {
  return {
      integer_param("max_rectifications", 6, 0, 50, "Eq. 11 rebuilds of a level at most"),
      number_param("max_trimmed_share", 0.05, 0.0, 1.0, "",
                   "largest share of a layer patch's area that may lie deeper than process.tau_max_mm under printed material "
                   "(cut away); more stops the stage with an error naming the level"),
      optional_number_param("voxel_mm", 0.0, 10.0, "mm", "thickness grid voxel (default: 2 process.tau_min_mm)", true),
      optional_number_param("band_mm", 0.0, 100.0, "mm",
                            "thickness grid band: distances are exact up to it (default: 4 process.tau0_mm)", true),
      bool_param("planar_baseline", true, "also slice with planar layers for the HT comparison (Fig. 27)"),
      choice_param("layers", "volume", {"surface", "volume"},
                   "what makes the layers: the paper's harmonic surfaces on the surface field's level loops, or the "
                   "level sets of the geodesic distance from the base inside the solid (an eikonal solve on a voxel grid)"),
      optional_number_param("volume_voxel_mm", 0.0, 10.0, "mm",
                            "voxel of the volume field (slice.layers = \"volume\"; default: process.tau_min_mm)", true),
      number_param("volume_rise", slice_defaults::volume_rise, 0.0, 0.95, "",
                   "λ: the volume field plus λ times the height, so that fronts meeting head-on (a ring's top) meet "
                   "in a valley opening upwards at atan λ from vertical, where the head fits (slice.layers = \"volume\"; "
                   "0: the plain geodesic distance)"),
      choice_param("thickness_queries", "trees", {"trees", "grid"},
                   "what answers the thickness queries: the per-surface AABB trees alone, or the OpenVDB grid with "
                   "closest-triangle indices first (trees beyond its band); both exact, the trees about 2.5 times faster"),
  };
}

DecompositionOptions options_from(const Params& p, const Params& process, const Params& contours_section,
                                  const Params& fill_section, const Params& harmonic_section) {
  DecompositionOptions o;
  o.choice = contours::options_from(contours_section, process).choice;
  o.fill = fill::options_from(fill_section, process);
  o.outside_tolerance = harmonic_section.number("outside_tolerance_mm");
  o.tau_min = process.number("tau_min_mm");
  o.tau_max = process.number("tau_max_mm");
  o.bead_width = process.number("step_over_mm");
  o.max_rectifications = static_cast<int>(p.integer("max_rectifications"));
  o.max_trimmed_share = p.number("max_trimmed_share");
  // Distances are exact whatever the voxel (closest-triangle indices + descent, trees beyond
  // the band); measured on the bunny, 2 τ_l gives the same thicknesses as τ_l in half the time.
  o.grid.voxel_size = p.optional_number("voxel_mm").value_or(2 * o.tau_min);
  o.grid.band = p.optional_number("band_mm").value_or(4 * process.number("tau0_mm"));
  o.grid.use_grid = p.choice("thickness_queries") == "grid";
  o.method = p.choice("layers") == "volume" ? LayerMethod::Volume : LayerMethod::Surface;
  o.volume.voxel = p.optional_number("volume_voxel_mm").value_or(o.tau_min);
  o.volume.rise = p.number("volume_rise");
  if (!(o.volume.voxel > 0)) throw InputError("slice.volume_voxel_mm must be positive (or \"none\")");
  if (!(o.grid.voxel_size > 0) || !(o.grid.band > 2 * o.grid.voxel_size))
    throw InputError("slice.voxel_mm must be positive and slice.band_mm more than two voxels");
  return o;
}

}  // namespace isolayer::slice
