#pragma once
// The paper's triangulation (Section 2.2, Fig. 9): an advancing front from the boundary,
// then Delaunay edge flips.
#include "planar_mesh.h"

namespace isolayer::fill {

struct AdvancingFrontOptions {
  double target_edge = 1.0;  // length of the edges the front creates, mm (FillOptions::target_edge in the fill stage)
  bool delaunay_flips = true;  // make the result Delaunay (boundary edges kept)
};

// Triangulates a polygon with holes by the rules of Fig. 9: at the front's smallest angle
// α_m, one triangle if α_m ≤ 80°, two with a new point on the bisector if α_m ≤ 130°,
// three with two new points on the trisectors otherwise; a new point closer than half the
// front's shortest edge to a front vertex is merged with it. Holes are joined to the front
// by bridges first. Adds no boundary vertices. Throws std::runtime_error if the front cannot
// advance (never for a simple polygon with holes inside it).
PlanarMesh advancing_front(const PolygonWithHoles& polygon, const AdvancingFrontOptions& options);

// Lawson flips until every interior edge is locally Delaunay; edges on the polygon's
// boundary are never flipped.
void make_delaunay(PlanarMesh& mesh);

}  // namespace isolayer::fill
