#pragma once
// δ* (Eq. 2): the geodesic distance on the surface to the base contour l0, zero on S0.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "field_method.h"
#include "mesh.h"

namespace isolayer::field {

// Exact polyhedral geodesic distance to the source vertices (CGAL Surface_mesh_shortest_path,
// the MMP algorithm the paper names): the ground truth, slow on large meshes.
Eigen::VectorXd exact_geodesics(const TriangleMesh& mesh, const std::vector<int>& sources);

}  // namespace isolayer::field
