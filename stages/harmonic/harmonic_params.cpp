#include "harmonic_params.h"

namespace isolayer::harmonic {

std::vector<ParamSpec> param_specs() {
  return {
      number_param("outside_tolerance_mm", 0.1, 0.0, 10.0, "mm",
                   "an interior layer vertex farther than this outside the part makes the layer be clipped to it "
                   "(the contour and its spline lie within the mesh's faceting of the surface)"),
  };
}

}  // namespace isolayer::harmonic
