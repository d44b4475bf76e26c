#pragma once
// The planar base S0 and its boundary l0 (Section 2.1): the faces on the lowest plane of
// the part whose normals point down.
#include <vector>

#include "mesh.h"
#include "mesh_geometry.h"

namespace isolayer::field {

struct BaseRegion {
  std::vector<bool> face_is_base;
  std::vector<bool> vertex_is_base;
  Loops l0;           // boundary loops of S0, vertex indices
  double z = 0;       // the base plane
  double area = 0;    // mm²
  std::size_t face_count = 0;
};

struct BaseOptions {
  double max_angle_deg = 1.0;  // a base face's normal is within this of -Z
};

// Finds the base. Throws InputError (prefixed by `what`) when no face lies flat on the
// lowest plane, naming field.cut_base_z as the fix.
BaseRegion find_base(const TriangleMesh& mesh, const BaseOptions& options, const std::string& what);

}  // namespace isolayer::field
