#pragma once
// Linear (midpoint) subdivision of a triangle mesh: each triangle split in four at its edges'
// midpoints, the surface unchanged. For a layer patch only one triangle wide (a thin wall
// meshed at the layer edge, about s_d), so that a distance from its boundary has interior
// vertices to rise at and its level sets are not broken into islands.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "mesh.h"

namespace isolayer {

struct Subdivision {
  TriangleMesh mesh;
  // Per vertex of `mesh`: the two vertices of the input it lies midway between (the same one
  // twice for the input's own vertices, which come first in their order).
  std::vector<std::array<int, 2>> parents;
  // Per-vertex rows of the input, linearly interpolated onto the subdivided mesh.
  // @throw std::invalid_argument where rows has fewer rows than the input had vertices
  Points3 interpolate(const Points3& rows) const;
};

// @param mesh any triangle mesh (mm); new vertices are numbered in the order of first use
// by faces (face by face, edge by edge), so the result depends on nothing but the input.
// @note faces keep their orientation; face f's four children are 4f .. 4f + 3.
Subdivision midpoint_subdivision(const TriangleMesh& mesh);

}  // namespace isolayer
