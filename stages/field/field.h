#pragma once
// The field stage's algorithm (Section 2.1): from a validated solid to the geodesic field δ*
// on its surface, the base S0 and the base contour l0. Pure: no files, no command line.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "base_region.h"
#include "field_result.h"
#include "geodesic_field.h"
#include "heat_geodesics.h"
#include "mesh.h"
#include "mesh_preparation.h"
#include "process_defaults.h"

namespace isolayer::field {

enum class RemeshMode { Auto, Always, Never };

struct FieldOptions {
  std::array<double, 3> rotate_deg{0, 0, 0};
  double scale = 1.0;
  std::optional<double> cut_base_z;  // mm, in the rotated and scaled frame, before the base moves to z = 0
  std::array<double, 3> build_volume_mm{400, 400, 400};
  // The part's size is checked for a unit mistake (issue 17): lower than one layer, a base
  // narrower than two beads, or beyond build_volume_mm is refused, with the scale that would
  // make it printable, unless check_size is false.
  double min_height_mm = process_defaults::tau_min_mm;    // one layer: process.tau_min_mm
  double min_base_mm = 2 * process_defaults::step_over_mm;  // two beads: 2 process.step_over_mm (no ring inside the outer one below)
  bool check_size = true;
  BaseOptions base;
  RemeshMode remesh = RemeshMode::Auto;
  RemeshOptions remesh_options;
  FieldMethod method = FieldMethod::Heat;
  HeatGeodesicsOptions heat;
};

// @param input the validated solid, mm
// @param what  names the input in error messages (the file name)
// @throw InputError (prefixed by `what`) for a part that fails the size check (check_size),
//        a base cut that misses the part, or no face lying flat on the build plate (find_base)
// @throw std::runtime_error when the geodesic field comes out non-finite (a solver failure)
FieldResult compute_field(const TriangleMesh& input, const FieldOptions& options, const std::string& what);

// The vertices of S0 (sources of δ*), in increasing order.
std::vector<int> base_vertices(const BaseRegion& base);

}  // namespace isolayer::field
