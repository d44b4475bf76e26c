#include "csg.h"

#include <CGAL/Polygon_mesh_processing/corefinement.h>

#include <cmath>
#include <stdexcept>

#include "cgal_surface.h"

namespace isolayer::test {

namespace PMP = CGAL::Polygon_mesh_processing;

TriangleMesh mesh_union(const TriangleMesh& a, const TriangleMesh& b) {
  cgal::Surface sa = cgal::to_surface(a), sb = cgal::to_surface(b), out;
  if (!PMP::corefine_and_compute_union(sa, sb, out)) throw std::runtime_error("union failed");
  return cgal::to_triangle_mesh(out);
}

TriangleMesh mesh_difference(const TriangleMesh& a, const TriangleMesh& b) {
  cgal::Surface sa = cgal::to_surface(a), sb = cgal::to_surface(b), out;
  if (!PMP::corefine_and_compute_difference(sa, sb, out)) throw std::runtime_error("difference failed");
  return cgal::to_triangle_mesh(out);
}

TriangleMesh rotated_about_y(const TriangleMesh& m, double deg, double cx, double cz) {
  TriangleMesh r = m;
  const double a = deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
  for (Eigen::Index i = 0; i < r.V.rows(); ++i) {
    const double x = m.V(i, 0) - cx, z = m.V(i, 2) - cz;
    r.V(i, 0) = cx + c * x + s * z;
    r.V(i, 2) = cz - s * x + c * z;
  }
  return r;
}

}  // namespace isolayer::test
