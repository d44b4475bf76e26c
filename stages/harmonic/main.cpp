// isolayer-harmonic fill.h5 field.h5 -o layers.h5: each planar layer mesh mapped onto its 3D
// contour by the harmonic map (Eq. 7-9), clipped to the part where it leaves it.
#include <tbb/parallel_for.h>

#include "clip_to_solid.h"
#include "field/field_io.h"
#include "fill_io.h"
#include "harmonic.h"
#include "harmonic_io.h"
#include "harmonic_params.h"
#include "log.h"
#include "parallel_each.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

void run(const StageContext& ctx) {
  const auto patches = fill::read_fill(ctx.inputs.at(0));
  const field::FieldResult part = field::read_field(ctx.inputs.at(1));
  const harmonic::SolidClipper solid(part.mesh);
  const double tolerance = ctx.params.number("outside_tolerance_mm");
  std::vector<harmonic::Layer> layers(patches.size());
  Progress progress("harmonic maps", static_cast<long>(patches.size()));
  parallel_each(
      patches.size(),
      [&](std::size_t i) {
        progress.step();
        const auto& p = patches[i];
        layers[i].level = p.level;
        layers[i].delta = p.delta;
        layers[i].pca_normal = p.patch.frame.dp;
        layers[i].mesh = harmonic::harmonic_layer(p.patch.planar, p.patch.position, p.patch.on_boundary);
        layers[i].outside_before = solid.outside_vertices(layers[i].mesh, p.patch.on_boundary, tolerance);
      },
      [&](std::size_t i) { return "layer patch " + std::to_string(i) + " at δ = " + std::to_string(patches[i].delta); });
  tbb::parallel_for(std::size_t{0}, layers.size(), [&](std::size_t i) {
    if (layers[i].outside_before == 0) return;
    layers[i].mesh = solid.clipped(layers[i].mesh, tolerance);
    layers[i].clipped = true;
  });
  std::size_t clipped = 0;
  for (const auto& l : layers) clipped += l.clipped;
  log_line(std::to_string(layers.size()) + " layer patches, " + std::to_string(clipped) + " clipped to the part");
  harmonic::write_layers(ctx.output, layers, ctx.provenance());
}

}  // namespace

int main(int argc, char** argv) {
  return stage_main(argc, argv,
                    {"harmonic", "Map each planar layer mesh onto its contour by the harmonic map (Eq. 7-9)",
                     {"FILL.h5", "FIELD.h5"}, harmonic::param_specs(), run});
}
