#pragma once
// δ* (Eq. 2): the geodesic distance on the surface to the base contour l0, zero on S0.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh.h"

namespace isolayer::field {

enum class FieldMethod { Heat, Exact, Height };
// @throw std::invalid_argument for a name other than "heat", "exact" or "height"
FieldMethod field_method(const std::string& name);
std::string field_method_name(FieldMethod m);

// Exact polyhedral geodesic distance to the source vertices (CGAL Surface_mesh_shortest_path,
// the MMP algorithm the paper names): the ground truth, slow on large meshes.
Eigen::VectorXd exact_geodesics(const TriangleMesh& mesh, const std::vector<int>& sources);

}  // namespace isolayer::field
