#pragma once
// Whether a layer patch's rings cover it (Section 3, Fig. 13): beads of width s_d centred on
// rings s_d apart leave no gap when every point of the patch lies within s_d/2 of a ring or
// of the boundary, except inside the innermost ring, whose ridge may lie up to s_d from it.
// A wrong in-layer distance shows as rings too far apart: points farther than that from
// every ring — holes in the printed layer (the path stage's limit: path.h, plan_patch). The check measures straight-line
// distances to the rings' segments and the boundary's edges, independently of the distance
// field the rings came from.
#include <Eigen/Core>
#include <vector>

#include "mesh.h"
#include "rings.h"

namespace isolayer::path {

struct RingCoverage {
  double farthest = 0;  // mm: the largest distance of a vertex from every ring and boundary edge
  int vertex = -1;      // that vertex (-1: no vertex off the boundary)
  bool within(double limit) const { return farthest <= limit; }
};

// The vertex of `layer` farthest from the rings and the boundary, searching up to `limit`
// (mm) around each vertex; a vertex with nothing within `limit` reports farthest = +inf.
// @param layer the patch, mm; @param on_boundary one flag per vertex (boundary edges are the
// edges with both ends flagged); @param rings as rings() made them; @param limit mm, > 0.
// @throw std::invalid_argument when limit is not positive or on_boundary does not match.
RingCoverage ring_coverage(const TriangleMesh& layer, const std::vector<bool>& on_boundary,
                           const std::vector<Ring>& rings, double limit);

}  // namespace isolayer::path
