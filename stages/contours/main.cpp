// isolayer-contours field.h5 -o contours.h5: iso-levels by Eq. 10, loops by Eq. 3-5, patches.
#include "contours.h"
#include "contours_io.h"
#include "contours_params.h"
#include "error.h"
#include "field/field_io.h"
#include "log.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

void run(const StageContext& ctx) {
  const field::FieldResult f = field::read_field(ctx.inputs.at(0));
  const contours::ContoursOptions o = contours::options_from(ctx.params, ctx.process);
  contours::check_levels(o.levels, f.delta_max);
  const contours::FieldSurface surface(f.mesh, f.delta, f.normals);
  const auto levels = contours::compute_levels(surface, contours::base_layer(f.mesh, f.base.l0.data), o);
  std::size_t patches = 0;
  for (const auto& l : levels) patches += l.patches.size();
  log_line(std::to_string(levels.size()) + " levels, " + std::to_string(patches) + " layer patches");
  contours::write_contours(ctx.output, levels, ctx.provenance());
}

}  // namespace

int main(int argc, char** argv) {
  return stage_main(argc, argv,
                    {"contours", "Choose iso-levels (Eq. 10), extract their loops (Eq. 3-5), group them into patches",
                     {"FIELD.h5"}, contours::param_specs(), run});
}
