#pragma once
// Conversions between our TriangleMesh and CGAL's Surface_mesh. CGAL's headers are heavy:
// include this only from the .cpp files that call CGAL.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "mesh.h"

namespace isolayer::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;

// Vertex i of the result is vertex i of the input. Throws InputError when the faces do not
// form a manifold surface.
Surface to_surface(const TriangleMesh& mesh);
// Vertices in the surface's index order (garbage collected first if needed).
TriangleMesh to_triangle_mesh(const Surface& surface);

}  // namespace isolayer::cgal
