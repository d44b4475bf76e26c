#pragma once
// Flattening a patch's loops into the plane (Section 2.2, Eq. 6): projection along the PCA
// direction d_p where that gives a simple polygon with holes, an injective map otherwise.
// The loops keep their points and their order: point i of loop l in the plane is point i
// of loop l in 3D, so the harmonic map (Eq. 7-9) can pin the planar boundary to the contour.
#include <vector>

#include "mesh.h"
#include "pca.h"
#include "planar_mesh.h"

namespace isolayer::fill {

// How a patch was flattened (stored in fill.h5 as patches/flattening).
enum class Flattening {
  Projection = 0,  // along d_p (Eq. 6)
  CircleMap = 1,   // a single loop to a circle of its perimeter, by arc length
  HoledDiskMap = 2  // outer loop to a circle, each hole to a circle placed inside it
};

struct FlatPatch {
  PolygonWithHoles polygon;  // outer counter-clockwise, holes clockwise
  Flattening method = Flattening::Projection;
  double hole_scale = 1;     // HoledDiskMap: radius of the hole circles over perimeter / 2π
};

// Whether the polygon is simple: no loop crosses itself or another, holes lie inside the
// outer loop and outside each other, windings as PolygonWithHoles requires.
bool is_valid_polygon(const PolygonWithHoles& polygon);

// Projects the loops (3D, outer first) onto the frame's (d1, d2) plane. If the result is
// not a valid polygon:
// - a single loop is mapped to a circle of the same perimeter by arc length (CircleMap);
// - a loop with holes is mapped to a multiply connected disk (HoledDiskMap): the outer
//   loop to a circle of its perimeter by arc length, each hole to a circle of its own
//   perimeter (clockwise, by arc length) centred where its 3D centroid falls in the disk by
//   inverse-distance weights of the outer loop's points (a convex combination, so inside
//   the disk), turned so its points face where their own images fall; the circles are then
//   pushed apart and inside the outer one by at least the loops' mean point spacing, and
//   shrunk together (hole_scale) only if that does not fit. The outer boundary is convex,
//   so the harmonic map of Eq. 7-9 has a convex outer boundary as Tutte's and Rado-Kneser-
//   Choquet's theorems want; the holes are convex too.
// @param loops  at least one loop of at least 3 points, outer first (counter-clockwise seen
//               from +frame.dp), then holes (clockwise); points roughly evenly spaced (mm)
// @param frame  the loops' PCA frame (Eq. 6)
// @throw std::runtime_error if even the disk map does not give a valid polygon (it should
//        not happen: holes are shrunk until they fit), naming the number of holes.
FlatPatch flatten(const std::vector<Points3>& loops, const PrincipalFrame& frame);

}  // namespace isolayer::fill
