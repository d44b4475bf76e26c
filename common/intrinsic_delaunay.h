#pragma once
// The intrinsic Delaunay triangulation of a triangle mesh (Bobenko & Springborn 2007; Sharp,
// Soliman & Crane 2019): the same vertices and the same metric, but edges flipped, as
// geodesics on the surface, until every edge is locally Delaunay (its two opposite angles sum
// to at most π). Its cotangent Laplacian has no negative weight on an interior edge (a
// boundary edge keeps its one opposite angle, obtuse or not), so with the boundary held fixed
// (the in-layer distance's sources) it satisfies the
// discrete maximum principle: a heat flow with positive boundary values stays positive
// everywhere. The extrinsic cotangent Laplacian of a mesh with strongly obtuse triangles does
// not (see heat_geodesics.h for what that did to the in-layer distance).
#include <Eigen/Core>

#include "mesh.h"

namespace isolayer {

// A triangulation known only by its edge lengths. Faces keep the input's orientation; the
// edge opposite corner c of face f has length L(f, c). After flips, two faces may share more
// than one edge and an edge may join a vertex to itself: intrinsic triangulations allow both.
struct IntrinsicTriangulation {
  Faces F;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> L;  // mm
  long flips = 0;  // edges flipped to reach it
};

// The input's own triangulation, as lengths (no flip).
// @param mesh a manifold triangle mesh (each edge in at most two faces), positions in mm.
// @throw std::invalid_argument when an edge is shared by more than two faces.
IntrinsicTriangulation intrinsic_triangulation(const TriangleMesh& mesh);

// The intrinsic Delaunay triangulation, by edge flips in a deterministic order (a queue
// seeded with the edges in the order they first appear in F). Boundary edges are never
// flipped. Terminates: each flip lowers the Dirichlet energy of the piecewise-linear
// interpolant, and there are finitely many triangulations of the vertices.
// @param mesh as for intrinsic_triangulation; degenerate faces (zero area) are left unflipped.
// @throw std::invalid_argument as intrinsic_triangulation.
IntrinsicTriangulation intrinsic_delaunay(const TriangleMesh& mesh);

// cot of the angle at corner c of face f of t, from its lengths (0 for a degenerate face).
double intrinsic_cot(const IntrinsicTriangulation& t, Eigen::Index f, int c);

// Area of face f of t by Heron's formula (stable form), mm².
double intrinsic_area(const IntrinsicTriangulation& t, Eigen::Index f);

}  // namespace isolayer
