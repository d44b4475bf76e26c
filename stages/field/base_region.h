#pragma once
// The planar base S0 and its boundary l0 (Section 2.1): the faces on the lowest plane of
// the part whose normals point down.
#include <vector>

#include "field_result.h"
#include "mesh.h"
#include "mesh_geometry.h"

namespace isolayer::field {

struct BaseOptions {
  double max_angle_deg = 1.0;  // a base face's normal is within this of -Z
};

// Finds the base. Throws InputError (prefixed by `what`) when no face lies flat on the
// lowest plane, naming field.cut_base_z as the fix.
BaseRegion find_base(const TriangleMesh& mesh, const BaseOptions& options, const std::string& what);

}  // namespace isolayer::field
