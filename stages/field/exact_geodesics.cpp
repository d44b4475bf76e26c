#include <CGAL/Surface_mesh_shortest_path.h>

#include "cgal_surface.h"
#include "geodesic_field.h"
#include "log.h"

namespace isolayer::field {

Eigen::VectorXd exact_geodesics(const TriangleMesh& mesh, const std::vector<int>& sources) {
  using Traits = CGAL::Surface_mesh_shortest_path_traits<cgal::Kernel, cgal::Surface>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  const cgal::Surface s = cgal::to_surface(mesh);
  ShortestPath paths(s);
  std::vector<cgal::Surface::Vertex_index> vs;
  for (int v : sources) vs.emplace_back(static_cast<cgal::Surface::size_type>(v));
  paths.add_source_points(vs.begin(), vs.end());
  paths.build_sequence_tree();
  Eigen::VectorXd d(mesh.V.rows());
  Progress progress("exact geodesics", static_cast<long>(mesh.V.rows()));
  for (auto v : s.vertices()) {
    d(static_cast<Eigen::Index>(v.idx())) = paths.shortest_distance_to_source_points(v).first;
    progress.update(static_cast<long>(v.idx()));
  }
  return d;
}

}  // namespace isolayer::field
