#include "delaunay_refinement.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace isolayer::fill {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Point = K::Point_2;

Point to_point(const Points2& p, Eigen::Index i) { return {p(i, 0), p(i, 1)}; }

// A point inside each hole: the centroid of the face just right of the hole's first edge
// (holes run clockwise, so their inside is on the right).
std::vector<Point> hole_seeds(const CDT& cdt, const PolygonWithHoles& poly, const std::vector<std::vector<CDT::Vertex_handle>>& handles) {
  std::vector<Point> seeds;
  for (std::size_t h = 1; h < poly.loops.size(); ++h) {
    const auto a = handles[h][0], b = handles[h][1];
    CDT::Face_handle f;
    int i;
    if (!cdt.is_edge(a, b, f, i)) throw std::runtime_error("delaunay_refinement: a hole edge is missing");
    // (f, i) is the edge; the face whose ccw order contains a then b has a-b on its left
    // side... take whichever of the two faces lies to the right of a->b.
    CDT::Face_handle g = f->neighbor(i);
    const auto right_of = [&](CDT::Face_handle face) {
      const Point c = CGAL::centroid(face->vertex(0)->point(), face->vertex(1)->point(), face->vertex(2)->point());
      return CGAL::orientation(a->point(), b->point(), c) == CGAL::RIGHT_TURN ? std::optional<Point>(c) : std::nullopt;
    };
    if (auto c = !cdt.is_infinite(f) ? right_of(f) : std::nullopt)
      seeds.push_back(*c);
    else if (auto c2 = !cdt.is_infinite(g) ? right_of(g) : std::nullopt)
      seeds.push_back(*c2);
  }
  return seeds;
}

// 100 times what a mesh of equilateral triangles of the target edge would need for the
// polygon's area and boundary, and a floor for small polygons with short edges.
std::size_t refinement_point_cap(const PolygonWithHoles& poly, double edge) {
  double area = 0, perimeter = 0;
  std::size_t corners = 0;
  for (const Points2& p : poly.loops) {
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      const Eigen::Index j = (i + 1) % p.rows();
      area += 0.5 * (p(i, 0) * p(j, 1) - p(j, 0) * p(i, 1));
      perimeter += (p.row(j) - p.row(i)).norm();
    }
    corners += static_cast<std::size_t>(p.rows());
  }
  const double needed = 2.31 * std::abs(area) / (edge * edge) + perimeter / edge + static_cast<double>(corners);
  return 10000 + static_cast<std::size_t>(100 * needed);
}

std::string too_many_points(const PolygonWithHoles& poly, double edge, std::size_t cap) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Points2& p : poly.loops)
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      lo = lo.cwiseMin(p.row(i).transpose());
      hi = hi.cwiseMax(p.row(i).transpose());
    }
  const Eigen::Vector2d size = hi - lo;
  return "delaunay_refinement: the polygon (" + std::to_string(poly.loops.size()) + " loops, " +
         std::to_string(size.x()) + " x " + std::to_string(size.y()) + " mm in its plane) needs more than " +
         std::to_string(cap) + " points for edges of " + std::to_string(edge) +
         " mm and the angle bound: a sliver or nearly touching loops, far thinner than the edge";
}

}  // namespace

PlanarMesh delaunay_refinement(const PolygonWithHoles& poly, const DelaunayRefinementOptions& o) {
  CDT cdt;
  std::vector<std::vector<CDT::Vertex_handle>> handles(poly.loops.size());
  for (std::size_t l = 0; l < poly.loops.size(); ++l) {
    const Points2& p = poly.loops[l];
    for (Eigen::Index i = 0; i < p.rows(); ++i) handles[l].push_back(cdt.insert(to_point(p, i)));
    for (std::size_t i = 0; i < handles[l].size(); ++i)
      cdt.insert_constraint(handles[l][i], handles[l][(i + 1) % handles[l].size()]);
  }
  std::size_t polygon_vertices = 0;
  for (const auto& l : handles) polygon_vertices += l.size();
  if (cdt.number_of_vertices() != polygon_vertices)
    throw std::runtime_error("delaunay_refinement: the polygon has repeated points");
  const std::vector<Point> seeds = hole_seeds(cdt, poly, handles);
  // Step by step (the same insertions as CGAL::refine_Delaunay_mesh_2) so that a polygon
  // that would need far more points than its size asks for fails loudly instead of eating
  // all memory: a sliver w wide needs about length / w points for the angle bound.
  CGAL::Delaunay_mesher_2<CDT, Criteria> mesher(cdt, Criteria(o.shape_bound, o.target_edge));
  mesher.set_seeds(seeds.begin(), seeds.end(), false);
  mesher.init();
  const std::size_t cap = refinement_point_cap(poly, o.target_edge);
  while (mesher.step_by_step_refine_mesh())
    if (cdt.number_of_vertices() > cap) throw std::runtime_error(too_many_points(poly, o.target_edge, cap));

  PlanarMesh mesh;
  std::map<CDT::Vertex_handle, int> index;
  std::vector<Point> points;
  std::vector<CDT::Vertex_handle> vertex_of;
  for (std::size_t l = 0; l < handles.size(); ++l)
    for (std::size_t i = 0; i < handles[l].size(); ++i) {
      index[handles[l][i]] = static_cast<int>(points.size());
      points.push_back(handles[l][i]->point());
      vertex_of.push_back(handles[l][i]);
      mesh.boundary_source.push_back({static_cast<int>(l), static_cast<int>(i), 0.0});
    }
  std::vector<std::array<int, 3>> triangles;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      const auto v = f->vertex(k);
      auto [it, inserted] = index.emplace(v, static_cast<int>(points.size()));
      if (inserted) {
        points.push_back(v->point());
        vertex_of.push_back(v);
        mesh.boundary_source.push_back({});
      }
      t[static_cast<std::size_t>(k)] = it->second;
    }
    triangles.push_back(t);
  }
  // Vertices added on constrained edges: find the polygon edge each lies on.
  for (std::size_t v = polygon_vertices; v < points.size(); ++v) {
    if (!cdt.are_there_incident_constraints(vertex_of[v])) continue;
    double best = std::numeric_limits<double>::infinity();
    PlanarMesh::BoundarySource src;
    for (std::size_t l = 0; l < poly.loops.size(); ++l) {
      const Points2& p = poly.loops[l];
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        const Eigen::Vector2d a = p.row(i), b = p.row((i + 1) % p.rows()), q(points[v].x(), points[v].y());
        const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        const double d = (a + t * (b - a) - q).norm();
        if (d < best) {
          best = d;
          src = {static_cast<int>(l), static_cast<int>(i), t};
        }
      }
    }
    const double scale = std::max(1.0, std::abs(points[v].x()) + std::abs(points[v].y()));
    if (best < 1e-9 * scale) mesh.boundary_source[v] = src;
  }
  mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i) mesh.vertices.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y();
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    mesh.triangles.row(static_cast<Eigen::Index>(i)) << triangles[i][0], triangles[i][1], triangles[i][2];
  return mesh;
}

}  // namespace isolayer::fill
