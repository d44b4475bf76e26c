#pragma once
// The cotangent Laplacian and the lumped mass matrix of a triangle mesh (Eq. 8's weights).
#include <Eigen/Sparse>

#include "intrinsic_delaunay.h"
#include "mesh.h"

namespace isolayer {

// The cotangent stiffness matrix K (n x n, symmetric positive semi-definite): for an edge
// ij, K_ij = -(cot α_ij + cot β_ij) / 2 with α, β the angles opposite it (Eq. 8); the
// diagonal makes each row sum to zero. K = -L for libigl's cotmatrix L.
Eigen::SparseMatrix<double> cotmatrix(const TriangleMesh& mesh);

// Barycentric lumped mass: a third of each incident face's area on the diagonal (n).
Eigen::VectorXd lumped_mass(const TriangleMesh& mesh);

// The same two matrices of a triangulation known by its lengths (an intrinsic Delaunay one:
// every edge weight then non-negative); n the vertex count (vertices no face uses get zeros).
Eigen::SparseMatrix<double> cotmatrix(const IntrinsicTriangulation& triangulation, Eigen::Index n);
Eigen::VectorXd lumped_mass(const IntrinsicTriangulation& triangulation, Eigen::Index n);

}  // namespace isolayer
