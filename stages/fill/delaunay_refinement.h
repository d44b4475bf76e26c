#pragma once
// Triangulation by CGAL's constrained Delaunay refinement (Mesh_2): a quality alternative to
// the paper's advancing front, with a bound on the smallest angle.
#include "planar_mesh.h"

namespace isolayer::fill {

struct DelaunayRefinementOptions {
  double target_edge = 1.0;  // mm: upper bound on edge length (FillOptions::target_edge in the fill stage)
  double shape_bound = 0.125;  // CGAL's B = sin² α: 0.125 bounds the smallest angle α at 20.7°
};

// Refinement may split polygon edges (to keep triangles well shaped next to them): the
// new vertices are listed after the polygon's own with their boundary_source (loop, edge, t).
// @param polygon loops in mm, no repeated points
// @param options edge bound (mm) and angle bound
// @throw std::runtime_error where the polygon repeats a point, or would need more than 100
// times the points its area and boundary ask for at the target edge (a sliver far thinner
// than the edge: the angle bound makes its points as close as it is wide)
PlanarMesh delaunay_refinement(const PolygonWithHoles& polygon, const DelaunayRefinementOptions& options);

}  // namespace isolayer::fill
