#pragma once
// The harmonic map of a planar layer mesh onto its 3D contour (Section 2.2, Eq. 7-9): the
// boundary is fixed to the contour, the interior minimises the Dirichlet energy
// Σ k_i ||q_i,1 - q_i,2||² with the cotangent spring weights k_i of Eq. 8 taken from the
// planar mesh (so the layer keeps the planar mesh's shape where it can).
#include <vector>

#include "mesh.h"
#include "planar_mesh.h"

namespace isolayer::harmonic {

// `position`: per vertex, the fixed 3D point where on_boundary, ignored elsewhere. One
// sparse Cholesky factorisation serves the three coordinates (Eq. 9's 3 × m unknowns).
// @throw std::runtime_error when the Laplacian cannot be factorised (a degenerate mesh)
TriangleMesh harmonic_layer(const fill::PlanarMesh& planar, const Points3& position, const std::vector<bool>& on_boundary);

}  // namespace isolayer::harmonic
