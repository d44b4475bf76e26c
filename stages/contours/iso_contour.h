#pragma once
// Iso-contours of a per-vertex field on a closed triangle mesh (Eq. 3-5).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "mesh.h"

namespace isolayer::contours {

// The unique edges of a mesh and, per face, the edge of each side (k, k+1).
struct MeshEdges {
  std::vector<std::array<int, 2>> vertices;  // (a, b) with a < b
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> of_face;
};
MeshEdges mesh_edges(const TriangleMesh& mesh);

// One closed iso-contour loop. Orientation: seen from outside the solid, the region above
// the level lies on the left, so on a part growing along +z outer loops run
// counter-clockwise seen from above and the loops of holes clockwise.
struct ContourLoop {
  Points3 points;                 // q_i on mesh edges (Eq. 5)
  Points3 normals;                // unit surface normals at q_i, from the vertex normals
  std::vector<std::array<int, 2>> edges;  // per point the crossed edge (below vertex, above vertex)
  int above_component = -1;       // component of the surface above the level it bounds
  int below_component = -1;       // and of the surface below
  double length() const;
};

struct IsoContour {
  double level = 0;
  std::vector<ContourLoop> loops;
  int point_loops = 0;  // loops that collapse to fewer than 3 distinct points (the level
                        // touches a local extremum exactly): nothing to print, counted
  std::vector<int> above_component_of_vertex;  // -1 for vertices below the level
  std::vector<int> below_component_of_vertex;  // -1 for vertices above it
};

// The level set {δ = level} (Eq. 3). Crossed edges are those of Eq. 4 under the rule that a
// vertex whose value equals the level counts as above it (a symbolic perturbation of the
// level downwards), so each crossed edge gives one point and each face 0 or 2 of them;
// where the level passes exactly through a vertex, the points of its edges coincide there
// and are kept once. Loops are listed from their smallest crossed edge id, so the result
// depends only on the mesh and the values.
// Loop components are left unset (-1): assign_components fills them in, for the contours
// that are kept (the level search extracts many that are not).
// @throw std::runtime_error when the mesh is not manifold or not closed along the level
IsoContour iso_contour(const TriangleMesh& mesh, const MeshEdges& edges, const Eigen::VectorXd& values,
                       const Points3& vertex_normals, double level);

// The components of the surface above and below the level, per vertex and per loop.
void assign_components(IsoContour& contour, const MeshEdges& edges, const Eigen::VectorXd& values);

}  // namespace isolayer::contours
