#include "rings.h"

#include <stdexcept>

#include "iso_contour.h"
#include "mesh_geometry.h"

namespace isolayer::path {

Eigen::VectorXd boundary_distance(const TriangleMesh& layer, const std::vector<bool>& on_boundary,
                                  const HeatGeodesicsOptions& options) {
  std::vector<int> sources;
  for (std::size_t v = 0; v < on_boundary.size(); ++v)
    if (on_boundary[v]) sources.push_back(static_cast<int>(v));
  if (sources.empty()) throw std::invalid_argument("boundary_distance: the layer patch has no boundary vertex");
  return heat_geodesics(layer, sources, options);
}

std::vector<Ring> rings(const TriangleMesh& layer, const Eigen::VectorXd& distance, const Points3& carried,
                        const RingOptions& o) {
  if (!(o.step_over > 0)) throw std::invalid_argument("rings: the step-over must be positive");
  const contours::MeshEdges edges = contours::mesh_edges(layer);
  const Points3 normals = vertex_normals(layer);
  std::vector<Ring> out;
  std::vector<int> previous_above;  // per vertex, the component above the previous level
  for (int k = 0;; ++k) {
    const double level = (o.first >= 0 ? o.first : 0.5 * o.step_over) + k * o.step_over;
    if (!(distance.maxCoeff() > level)) break;
    contours::IsoContour c = contours::iso_contour(layer, edges, distance, normals, level);
    contours::assign_components(c, edges, distance);
    for (const auto& loop : c.loops) {
      if (loop.points.rows() < 3) continue;
      Ring r;
      r.level = k;
      r.component = loop.above_component;
      const int inside = loop.edges.front()[1];  // a vertex above the level, inside the ring
      if (k > 0) r.parent = previous_above[static_cast<std::size_t>(inside)];
      for (Eigen::Index i = 0; i < loop.points.rows(); ++i) {
        const auto [below, above] = loop.edges[static_cast<std::size_t>(i)];
        const double span = distance(above) - distance(below);
        const double t = span > 0 ? (level - distance(below)) / span : 0.0;
        r.points.emplace_back(loop.points.row(i).transpose());
        r.carried.emplace_back(((1 - t) * carried.row(below) + t * carried.row(above)).transpose());
      }
      out.push_back(std::move(r));
    }
    previous_above = std::move(c.above_component_of_vertex);
  }
  return out;
}

}  // namespace isolayer::path
