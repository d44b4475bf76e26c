#include "cgal_surface.h"

#include "error.h"

namespace isolayer::cgal {

Surface to_surface(const TriangleMesh& m) {
  Surface s;
  std::vector<Surface::Vertex_index> vs;
  vs.reserve(static_cast<std::size_t>(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) vs.push_back(s.add_vertex(Point(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (s.add_face(vs[m.F(f, 0)], vs[m.F(f, 1)], vs[m.F(f, 2)]) == Surface::null_face())
      throw InputError("face " + std::to_string(f) + " cannot be added: the faces do not form a manifold surface");
  return s;
}

TriangleMesh to_triangle_mesh(const Surface& input) {
  Surface s = input;
  if (s.has_garbage()) s.collect_garbage();
  TriangleMesh m;
  m.V.resize(static_cast<Eigen::Index>(s.number_of_vertices()), 3);
  for (auto v : s.vertices()) {
    const Point& p = s.point(v);
    m.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  m.F.resize(static_cast<Eigen::Index>(s.number_of_faces()), 3);
  Eigen::Index f = 0;
  for (auto face : s.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(s.halfedge(face), s)) {
      if (k == 3) throw std::logic_error("to_triangle_mesh: a face has more than three vertices");
      m.F(f, k++) = static_cast<int>(v.idx());
    }
    ++f;
  }
  return m;
}

}  // namespace isolayer::cgal
