// isolayer-slice field.h5 -o slice.h5: Section 2.3's Curved_Layer_Decomposition with Eq. 11
// rectification against the printed part's exact distances, and the same analysis on planar
// layers (δ = z, equal spacing, as many layers) for the HT comparison of Fig. 27.
#include "clip_to_solid.h"
#include "contours_params.h"
#include "decomposition.h"
#include "error.h"
#include "field/field_io.h"
#include "fill_params.h"
#include "harmonic_params.h"
#include "log.h"
#include "point_text.h"
#include "slice_io.h"
#include "slice_params.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

void run(const StageContext& ctx) {
  const field::FieldResult f = field::read_field(ctx.inputs.at(0));
  const harmonic::SolidClipper solid(f.mesh);
  const slice::DecompositionOptions o = slice::options_from(ctx.params, ctx.process, ctx.also.at("contours"),
                                                              ctx.also.at("fill"), ctx.also.at("harmonic"));
  const slice::Decomposition curved = [&] {
    try {
      return slice::decompose(f, solid, o);
    } catch (const InputError& e) {
      throw InputError(ctx.inputs.at(0).string() + ": " + e.what());
    }
  }();
  if (curved.too_thin.vertices)
    log_line("warning: " + std::to_string(curved.too_thin.vertices) + " vertices of the part lie in features thinner than the " +
             "volume field's voxel and narrower than a bead, and are not printed: up to " +
             std::to_string(curved.too_thin.max_distance) + " mm from everything printed, at " + point_text(curved.too_thin.worst) +
             " (a smaller slice.volume_voxel_mm reaches thinner features; the verifier judges what is missing)");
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
                       {"FIELD.h5"}, slice::param_specs(), run};
  program.also_reads = {{"contours", contours::param_specs()}, {"fill", fill::param_specs()}, {"harmonic", harmonic::param_specs()}};
  return stage_main(argc, argv, program);
}
