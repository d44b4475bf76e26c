// isolayer-slice field.h5 -o slice.h5: Section 2.3's Curved_Layer_Decomposition with Eq. 11
// rectification against an OpenVDB grid of the printed part, and the same analysis on planar
// layers (δ = z, equal spacing, as many layers) for the HT comparison of Fig. 27.
#include "clip_to_solid.h"
#include "contours_params.h"
#include "decomposition.h"
#include "error.h"
#include "field_io.h"
#include "fill_params.h"
#include "harmonic_params.h"
#include "log.h"
#include "slice_io.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

std::vector<ParamSpec> slice_params() {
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
      choice_param("thickness_queries", "trees", {"trees", "grid"},
                   "what answers the thickness queries: the per-surface AABB trees alone, or the OpenVDB grid with "
                   "closest-triangle indices first (trees beyond its band); both exact, the trees about 2.5 times faster"),
  };
}

void run(const StageContext& ctx) {
  const field::FieldResult f = field::read_field(ctx.inputs.at(0));
  const harmonic::SolidClipper solid(f.mesh);
  slice::DecompositionOptions o;
  o.choice = contours::options_from(ctx.also.at("contours"), ctx.process).choice;
  o.fill = fill::options_from(ctx.also.at("fill"), ctx.process);
  o.outside_tolerance = ctx.also.at("harmonic").number("outside_tolerance_mm");
  o.tau_min = ctx.process.number("tau_min_mm");
  o.tau_max = ctx.process.number("tau_max_mm");
  o.max_rectifications = static_cast<int>(ctx.params.integer("max_rectifications"));
  o.max_trimmed_share = ctx.params.number("max_trimmed_share");
  // Distances are exact whatever the voxel (closest-triangle indices + descent, trees beyond
  // the band); measured on the bunny, 2 τ_l gives the same thicknesses as τ_l in half the time.
  o.grid.voxel_size = ctx.params.optional_number("voxel_mm").value_or(2 * o.tau_min);
  o.grid.band = ctx.params.optional_number("band_mm").value_or(4 * ctx.process.number("tau0_mm"));
  o.grid.use_grid = ctx.params.choice("thickness_queries") == "grid";
  o.method = ctx.params.choice("layers") == "volume" ? slice::LayerMethod::Volume : slice::LayerMethod::Surface;
  o.volume.voxel = ctx.params.optional_number("volume_voxel_mm").value_or(o.tau_min);
  if (!(o.volume.voxel > 0)) throw InputError("slice.volume_voxel_mm must be positive (or \"none\")");
  if (!(o.grid.voxel_size > 0) || !(o.grid.band > 2 * o.grid.voxel_size))
    throw InputError("slice.voxel_mm must be positive and slice.band_mm more than two voxels");
  const slice::Decomposition curved = [&] {
    try {
      return slice::decompose(f, solid, o);
    } catch (const InputError& e) {
      throw InputError(ctx.inputs.at(0).string() + ": " + e.what());
    }
  }();
  slice::Decomposition planar;
  if (ctx.params.boolean("planar_baseline") && !curved.levels.empty()) {
    slice::DecompositionOptions p = o;
    p.method = slice::LayerMethod::Surface;
    p.fixed_interval = f.mesh.V.col(2).maxCoeff() / static_cast<double>(curved.levels.size() + 1);
    planar = slice::decompose(f, solid, p);
  }
  int rectified = 0;
  for (const auto& l : curved.levels) rectified += l.rectifications;
  log_line(std::string(curved.method == slice::LayerMethod::Volume ? "volume" : "surface") + " field: " +
           std::to_string(curved.levels.size()) + " layers (" + std::to_string(curved.patches.size()) + " patches), " +
           std::to_string(rectified) + " Eq. 11 rebuilds, " + std::to_string(curved.intersections) + " intersections" +
           (curved.method == slice::LayerMethod::Volume ? ", " + std::to_string(curved.flat_levels) + " levels on flat faces"
                                                        : std::string()));
  slice::write_slice(ctx.output, curved, planar, ctx.process.number("ht_threshold"), ctx.provenance());
}

}  // namespace

int main(int argc, char** argv) {
  StageProgram program{"slice", "Curved-layer decomposition with Eq. 11 rectification and HT ratios (Section 2.3, Eq. 1)",
                       {"FIELD.h5"}, slice_params(), run};
  program.also_reads = {{"contours", contours::param_specs()}, {"fill", fill::param_specs()}, {"harmonic", harmonic::param_specs()}};
  return stage_main(argc, argv, program);
}
