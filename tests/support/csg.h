#pragma once
// Boolean operations on closed meshes for building test solids (CGAL corefinement).
#include "mesh.h"

namespace isolayer::test {

TriangleMesh mesh_union(const TriangleMesh& a, const TriangleMesh& b);
TriangleMesh mesh_difference(const TriangleMesh& a, const TriangleMesh& b);
// The mesh rotated about the y axis by `deg` degrees around the point (cx, 0, cz).
TriangleMesh rotated_about_y(const TriangleMesh& m, double deg, double cx, double cz);

}  // namespace isolayer::test
