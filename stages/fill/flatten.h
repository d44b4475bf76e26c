#pragma once
// Flattening a patch's loops into the plane (Section 2.2, Eq. 6): projection along the PCA
// direction d_p where that gives a simple polygon with holes, an injective map otherwise.
#include <vector>

#include "mesh.h"
#include "pca.h"
#include "planar_mesh.h"

namespace isolayer::fill {

enum class Flattening { Projection = 0, CircleMap = 1 };

struct FlatPatch {
  PolygonWithHoles polygon;  // outer counter-clockwise, holes clockwise
  Flattening method = Flattening::Projection;
};

// Whether the polygon is simple: no loop crosses itself or another, holes lie inside the
// outer loop and outside each other, windings as PolygonWithHoles requires.
bool is_valid_polygon(const PolygonWithHoles& polygon);

// Projects the loops (3D, outer first) onto the frame's (d1, d2) plane. If the result is
// not a valid polygon and the patch is a single loop, maps the loop to a circle of the
// same perimeter by arc length (injective by construction) and says so. A patch with holes
// whose projection is not simple throws std::runtime_error: no injective flattening for it
// is implemented.
FlatPatch flatten(const std::vector<Points3>& loops, const PrincipalFrame& frame);

}  // namespace isolayer::fill
