#pragma once
// Small per-element quantities on a triangle mesh, in the libigl manner: inputs and outputs
// explicit, nothing hidden.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesh.h"

namespace isolayer {

// Unit face normals (m x 3), counter-clockwise orientation.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> face_normals(const TriangleMesh& mesh);
// Face areas (m).
Eigen::VectorXd face_areas(const TriangleMesh& mesh);
// Unit vertex normals (n x 3), weighted by the face angle at the vertex (Thürmer-Wüthrich),
// which does not depend on how a flat region happens to be triangulated.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(const TriangleMesh& mesh);
double mean_edge_length(const TriangleMesh& mesh);
// Volume enclosed by a closed, outward-oriented mesh (divergence theorem), mm³.
double enclosed_volume(const TriangleMesh& mesh);
// Genus of a closed connected mesh from its Euler characteristic V - E + F = 2 - 2g.
int genus(const TriangleMesh& mesh);

// Closed loops of vertex indices, CSR: loop k is data[offsets[k] .. offsets[k+1]).
struct Loops {
  std::vector<std::int64_t> data;
  std::vector<std::int64_t> offsets{0};
  std::size_t count() const { return offsets.size() - 1; }
};

// The boundary of a set of faces (selected[f]): the edges with a selected face on one side
// only, chained into closed loops that run counter-clockwise around the selection (seen from
// the side its normals point to). Loops are started from their smallest vertex index and
// listed in increasing order of it, so the result does not depend on the face order.
// Throws std::runtime_error when the boundary is not a set of simple loops (a bow-tie vertex).
Loops boundary_loops(const TriangleMesh& mesh, const std::vector<bool>& selected);

// Per vertex: lies on an edge that only one face uses (no loop tracing, so bow-tie vertices,
// which clipping can leave, are fine).
std::vector<bool> boundary_vertices(const TriangleMesh& mesh);

}  // namespace isolayer
