#include "contours_params.h"

#include "error.h"

namespace isolayer::contours {

std::vector<ParamSpec> param_specs() {
  return {
      number_param("tolerance", 0.01, 0.0, 1.0, "", "Eq. 10 search ends when |τ̄ - τ0| <= tolerance · τ0", true),
      integer_param("max_iterations", 12, 1, 100, "Eq. 10 iterations per level at most"),
      list_param("levels_mm", {}, 0, "mm", "explicit iso-levels instead of Eq. 10 (increasing, inside (0, δ*max))", 0.0,
                 std::numeric_limits<double>::infinity(), true),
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

ContoursOptions options_from(const Params& p, const Params& process) {
  ContoursOptions o;
  o.choice.target_thickness = process.number("tau0_mm");
  o.choice.tolerance = p.number("tolerance");
  o.choice.max_iterations = static_cast<int>(p.integer("max_iterations"));
  o.levels = p.list("levels_mm");
  return o;
}

}  // namespace isolayer::contours
