#pragma once
// Synthetic solids with known answers, for tests.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mesh.h"

namespace isolayer::test {

// A solid of revolution about the z axis: `profile` is a closed polygon in the (r, z)
// half-plane, in either direction (faces come out outward); points with
// r = 0 become poles. `segments` around the axis.
TriangleMesh revolve(const std::vector<std::pair<double, double>>& profile, int segments);

// Closed cylinder of radius r and height h on z = 0, `rings` rows of vertices up the wall.
TriangleMesh cylinder(double r, double h, int segments, int rings);
// The kind CAD and OpenSCAD export: the wall made of full-height slivers only.
TriangleMesh sliver_cylinder(double r, double h, int segments);
// Cone frustum: bottom radius r0 on z = 0, top radius r1 at z = h.
TriangleMesh frustum(double r0, double r1, double h, int segments, int rings);
// Hemisphere of radius r on a disk base at z = 0.
TriangleMesh hemisphere(double r, int segments, int rings);
// Tube: annulus r_in..r_out standing on z = 0, height h.
TriangleMesh tube(double r_in, double r_out, double h, int segments, int rings);
// Axis-aligned box [x0,x1]×[y0,y1]×[z0,z1].
TriangleMesh box(double x0, double y0, double z0, double x1, double y1, double z1);

// An open disk of radius r in the plane z = 0 (counter-clockwise seen from +z), made of
// `rings` concentric rings of 6i vertices each: nearly equilateral triangles of edge r/rings.
TriangleMesh disk(double r, int rings);

// The graph z = f(x, y) over [x0, x1] x [y0, y1] as nx x ny cells of two triangles each
// (counter-clockwise seen from +z).
TriangleMesh height_field(double x0, double x1, double y0, double y1, int nx, int ny,
                          const std::function<double(double, double)>& f);

// Meshes concatenated (several bodies in one mesh).
TriangleMesh combined(const TriangleMesh& a, const TriangleMesh& b);

}  // namespace isolayer::test
