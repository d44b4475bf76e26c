#include "field_params.h"

#include <limits>

#include "error.h"

namespace isolayer::field {

std::vector<ParamSpec> param_specs() {
  return {
      choice_param("method", "heat", {"heat", "exact", "height"},
                   "δ* by the heat method, by exact polyhedral geodesics (slow), or δ* = z (planar baseline)"),
      number_param("heat_time_factor", 1.0, 0.0, 1000.0, "", "heat method diffusion time t = factor · h²", true),
      integer_param("heat_refinements", 0, 0, 20,
                    "passes re-integrating the normalised gradient (removes the heat method's short bias)"),
      list_param("rotate_deg", {0, 0, 0}, 3, "deg", "rotation of the input about x, then y, then z"),
      number_param("scale", 1.0, 0.0, 1e6, "", "uniform scale of the input (after rotation)", true),
      optional_number_param("cut_base_z", -1e9, 1e9, "mm",
                            "clip the part below this z (after rotation and scale) and cap it to make a flat base"),
      number_param("base_angle_deg", 1.0, 0.0, 45.0, "deg", "a base face's normal lies within this of -Z"),
      list_param("build_volume_mm", {400, 400, 400}, 3, "mm", "largest part the machine builds (x, y, z)", 0.0,
                 std::numeric_limits<double>::infinity(), true),
      bool_param("check_size", true,
                 "refuse a part lower than one layer (process.tau_min_mm), with a base narrower than two beads (2 "
                 "process.step_over_mm) or beyond build_volume_mm, as drawn in another unit; false plans it as it is"),
      choice_param("remesh", "auto", {"auto", "always", "never"},
                   "isotropic remeshing where faces are too long or thin (auto), everywhere, or not at all"),
      optional_number_param("remesh_edge_mm", 0.0, 100.0, "mm", "target edge length (default: process.step_over_mm)",
                            true),
      number_param("remesh_max_aspect", 8.0, 1.0, 1e6, "", "longest edge / shortest height above which a face is remeshed"),
      integer_param("remesh_iterations", 3, 1, 50, "isotropic remeshing iterations"),
      optional_number_param("remesh_tolerance_mm", 0.0, 100.0, "mm",
                            "largest distance allowed between the remeshed surface and the input (default: 0.3 x "
                            "the remesh edge); beyond it, or where faces cross, the input is kept as given there",
                            true),
  };
}

FieldOptions options_from(const Params& p, const Params& process) {
  FieldOptions o;
  const auto& rot = p.list("rotate_deg");
  o.rotate_deg = {rot[0], rot[1], rot[2]};
  o.scale = p.number("scale");
  o.cut_base_z = p.optional_number("cut_base_z");
  const auto& vol = p.list("build_volume_mm");
  for (double v : vol)
    if (!(v > 0)) throw InputError("field.build_volume_mm: every size must be positive");
  o.build_volume_mm = {vol[0], vol[1], vol[2]};
  o.min_height_mm = process.number("tau_min_mm");
  o.min_base_mm = 2 * process.number("step_over_mm");
  o.check_size = p.boolean("check_size");
  o.base.max_angle_deg = p.number("base_angle_deg");
  const std::string& remesh = p.choice("remesh");
  o.remesh = remesh == "auto" ? RemeshMode::Auto
             : remesh == "always" ? RemeshMode::Always
                                  : RemeshMode::Never;
  const auto edge = p.optional_number("remesh_edge_mm");
  if (edge && !(*edge > 0)) throw InputError("field.remesh_edge_mm must be positive (or \"none\")");
  o.remesh_options.target_edge = edge.value_or(process.number("step_over_mm"));
  o.remesh_options.max_aspect = p.number("remesh_max_aspect");
  o.remesh_options.iterations = static_cast<int>(p.integer("remesh_iterations"));
  o.remesh_options.tolerance = p.optional_number("remesh_tolerance_mm");
  if (o.remesh_options.tolerance && !(*o.remesh_options.tolerance > 0))
    throw InputError("field.remesh_tolerance_mm must be positive (or \"none\")");
  o.method = field_method(p.choice("method"));
  o.heat.time_factor = p.number("heat_time_factor");
  o.heat.refinements = static_cast<int>(p.integer("heat_refinements"));
  return o;
}

}  // namespace isolayer::field
