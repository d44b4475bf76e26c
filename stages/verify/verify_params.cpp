#include "verify_params.h"

#include <numbers>

#include "error.h"

namespace isolayer::verify {

std::vector<ParamSpec> param_specs() {
  return {
      number_param("voxel_mm", 0.25, 0, 100, "mm", "voxel of the verifier's grid (beads, interior, printed material)", true),
      number_param("sample_spacing_mm", 0.5, 0, 100, "mm", "longest bead sample along a print move", true),
      number_param("reach_mm", 0.25, 0, 10, "mm", "an interior point this close to a bead (in whole voxels, max-norm) counts as covered"),
      number_param("outside_tolerance_mm", 0.25, 0, 100, "mm",
                   "a bead sample's centre farther than this outside the part is outside (at least 0.87 voxel_mm)"),
      number_param("support_tolerance_mm", 0.05, 0, 10, "mm",
                   "a bead edge's support region (within HT·τ of it and HT's half-angle of the axis) reaches this much farther"),
      bool_param("planar_baseline", true, "also measure the unsupported area of planar layers of process.tau0_mm (the comparison)"),
      number_param("planar_cell_mm", 0.1, 0, 10, "mm", "column cells of the planar baseline's layers", true),
      integer_param("max_voxels", 200000000, 1000, 4000000000LL, "largest grid the verifier may allocate (4 bytes each, 5 with the interior)"),
      number_param("min_volume_ratio", 0.95, 0, 10, "", "deposited volume over the part's volume, at least"),
      number_param("max_volume_ratio", 1.05, 0, 10, "", "deposited volume over the part's volume, at most"),
      number_param("min_coverage", 0.97, 0, 1, "", "share of the part's interior within reach of a bead, at least"),
      number_param("max_outside", 0.005, 0, 1, "", "share of bead samples outside the part, at most"),
      number_param("max_unsupported_ratio", 0.1, 0, 1000, "", "unsupported bead area over planar slicing's, at most"),
      number_param("unsupported_floor_mm2", 5, 0, 1e9, "mm²", "unsupported bead area always allowed"),
      integer_param("max_collisions", 0, 0, 1000000000, "moves whose printhead ([machine], oriented as the machine file turns it) hits material or the plate, at most"),
      bool_param("accept", false, "accept a plan that fails these thresholds (exit 0 with a warning instead of 3)"),
  };
}

VerifyOptions options_from(const Params& p, const Params& process, const machine::Machine& machine) {
  VerifyOptions o;
  o.head = machine.head;
  o.check = machine.check;
  o.plate = machine.plate;
  o.sweep_tolerance = machine.sweep_tolerance;
  o.sampling.laying_mm = process.number("step_over_mm");
  o.sampling.bead_width = process.number("step_over_mm");
  o.sampling.filament_diameter = process.number("filament_diameter_mm");
  o.sampling.spacing = p.number("sample_spacing_mm");
  o.voxel = p.number("voxel_mm");
  o.reach = p.number("reach_mm");
  o.outside_tolerance = p.number("outside_tolerance_mm");
  if (o.outside_tolerance < 0.8660254037844386 * o.voxel)
    throw InputError("verify.outside_tolerance_mm = " + param_text(o.outside_tolerance) +
                     " is below 0.87 verify.voxel_mm = " + param_text(o.voxel) +
                     ": the verifier's inside test is exact only beyond half a voxel's diagonal");
  o.ht_threshold = process.number("ht_threshold");
  o.support_tolerance = p.number("support_tolerance_mm");
  o.planar_layer = p.boolean("planar_baseline") ? process.number("tau0_mm") : 0;
  o.planar_cell = p.number("planar_cell_mm");
  o.max_voxels = static_cast<std::size_t>(p.integer("max_voxels"));
  o.thresholds.min_volume_ratio = p.number("min_volume_ratio");
  o.thresholds.max_volume_ratio = p.number("max_volume_ratio");
  if (!(o.thresholds.min_volume_ratio <= o.thresholds.max_volume_ratio))
    throw InputError("verify.min_volume_ratio must not exceed verify.max_volume_ratio");
  o.thresholds.min_coverage = p.number("min_coverage");
  o.thresholds.max_outside = p.number("max_outside");
  o.thresholds.max_unsupported_ratio = p.number("max_unsupported_ratio");
  o.thresholds.unsupported_floor = p.number("unsupported_floor_mm2");
  o.thresholds.max_collisions = static_cast<std::size_t>(p.integer("max_collisions"));
  return o;
}

}  // namespace isolayer::verify
