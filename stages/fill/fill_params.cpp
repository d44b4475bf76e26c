#include "fill_params.h"

#include "error.h"

namespace isolayer::fill {

std::vector<ParamSpec> param_specs() {
  return {
      optional_number_param("edge_mm", 0.0, 100.0, "mm", "target edge length of layer meshes (default: process.step_over_mm)",
                            true),
      number_param("chordal_error_mm", 0.05, 0.0, 10.0, "mm", "ε0: largest distance between a loop's spline and its chords", true),
      choice_param("triangulation", "delaunay", {"delaunay", "advancing_front"},
                   "CGAL Delaunay refinement (quality bound), or the paper's advancing front (Fig. 9) with Delaunay flips"),
  };
}

FillOptions options_from(const Params& fill, const Params& process) {
  FillOptions o;
  const auto edge = fill.optional_number("edge_mm");
  if (edge && !(*edge > 0)) throw InputError("fill.edge_mm must be positive (or \"none\")");
  o.target_edge = edge.value_or(process.number("step_over_mm"));
  o.max_chordal_error = fill.number("chordal_error_mm");
  o.method = fill.choice("triangulation") == "delaunay" ? TriangulationMethod::DelaunayRefinement
                                                        : TriangulationMethod::AdvancingFront;
  return o;
}

}  // namespace isolayer::fill
