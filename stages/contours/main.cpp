// isolayer-contours field.h5 -o contours.h5: iso-levels by Eq. 10, loops by Eq. 3-5, patches.
#include "contours.h"
#include "contours_io.h"
#include "error.h"
#include "field_io.h"
#include "log.h"
#include "stage_cli.h"

using namespace isolayer;

namespace {

std::vector<ParamSpec> contours_params() {
  return {
      number_param("tolerance", 0.01, 0.0, 1.0, "", "Eq. 10 search ends when |τ̄ - τ0| <= tolerance · τ0", true),
      integer_param("max_iterations", 12, 1, 100, "Eq. 10 iterations per level at most"),
      list_param("levels_mm", {}, 0, "mm", "explicit iso-levels instead of Eq. 10 (increasing, inside (0, δ*max))"),
  };
}

void check_levels(const std::vector<double>& levels, double delta_max) {
  double previous = 0;
  for (double l : levels) {
    if (!(l > previous) || !(l < delta_max))
      throw InputError("contours.levels_mm: level " + param_text(l) + " is outside (" + param_text(previous) + ", " +
                       param_text(delta_max) + ") mm: levels must increase and lie below δ*max");
    previous = l;
  }
}

void run(const StageContext& ctx) {
  const field::FieldResult f = field::read_field(ctx.inputs.at(0));
  contours::ContoursOptions o;
  o.choice.target_thickness = ctx.process.number("tau0_mm");
  o.choice.tolerance = ctx.params.number("tolerance");
  o.choice.max_iterations = static_cast<int>(ctx.params.integer("max_iterations"));
  o.levels = ctx.params.list("levels_mm");
  check_levels(o.levels, f.delta_max);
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
                     {"FIELD.h5"}, contours_params(), run});
}
