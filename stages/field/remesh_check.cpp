#include "remesh_check.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <unordered_set>

#include "cgal_surface.h"
#include "hash.h"

namespace isolayer::field {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using cgal::Point;
using cgal::Surface;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Surface>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<cgal::Kernel, Primitive>>;

Eigen::Vector3d vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

// A face by its corners' coordinates, starting from the smallest corner (so the same
// triangle in two meshes compares equal whatever its vertex numbers and first corner).
using Corners = std::array<double, 9>;
struct CornersHash {
  std::size_t operator()(const Corners& c) const { return hash_bytes(c.data(), sizeof c); }
};

Corners corners(const Surface& s, Surface::Face_index f) {
  std::array<Point, 3> p;
  int k = 0;
  for (auto v : CGAL::vertices_around_face(s.halfedge(f), s)) p[static_cast<std::size_t>(k++)] = s.point(v);
  const auto first = std::min_element(p.begin(), p.end()) - p.begin();
  Corners c;
  for (std::size_t i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[3 * i + static_cast<std::size_t>(j)] = p[(static_cast<std::size_t>(first) + i) % 3][j];
  return c;
}

// The faces of `s` that are not also faces of `other`: where remeshing changed the surface.
// Elsewhere the two coincide and their distance is zero, so only these are measured (on
// the bunny they are a fifth of the faces).
std::vector<Surface::Face_index> changed_faces(const Surface& s, const Surface& other) {
  std::unordered_set<Corners, CornersHash> theirs;
  theirs.reserve(other.number_of_faces());
  for (auto f : other.faces()) theirs.insert(corners(other, f));
  std::vector<Surface::Face_index> out;
  for (auto f : s.faces())
    if (!theirs.count(corners(s, f))) out.push_back(f);
  return out;
}

// The sample points of some faces: their centroids, and with `with_corners` their corners
// (each once).
std::vector<Point> samples(const Surface& s, const std::vector<Surface::Face_index>& faces, bool with_corners) {
  std::vector<Point> out;
  std::vector<bool> seen(s.number_of_vertices(), !with_corners);
  for (auto f : faces) {
    const auto h = s.halfedge(f);
    out.push_back(CGAL::centroid(s.point(s.source(h)), s.point(s.target(h)), s.point(s.target(s.next(h)))));
    for (auto v : CGAL::vertices_around_face(h, s))
      if (!seen[v.idx()]) {
        seen[v.idx()] = true;
        out.push_back(s.point(v));
      }
  }
  return out;
}

// Distances from the samples of `from` to the faces `to` of `onto`: the largest, and the
// samples beyond the tolerance added to the defects. Each query is independent and the
// reduction runs in sample order, so the answer does not depend on the thread count.
void deviation(const std::vector<Point>& from, const Surface& onto, const std::vector<Surface::Face_index>& to,
               double tolerance, RemeshDefects& d) {
  if (from.empty() || to.empty()) return;
  Tree tree(to.begin(), to.end(), onto);
  tree.accelerate_distance_queries();
  std::vector<double> dist2(from.size());
  tbb::parallel_for(std::size_t{0}, from.size(), [&](std::size_t i) { dist2[i] = tree.squared_distance(from[i]); });
  const double tol2 = tolerance * tolerance;
  for (std::size_t i = 0; i < from.size(); ++i) {
    d.hausdorff_mm = std::max(d.hausdorff_mm, std::sqrt(dist2[i]));
    if (dist2[i] > tol2) {
      ++d.far_points;
      d.where.push_back(vec(from[i]));
    }
  }
}

long euler_characteristic(const Surface& s) {
  return static_cast<long>(s.number_of_vertices()) - static_cast<long>(s.number_of_edges()) +
         static_cast<long>(s.number_of_faces());
}

std::size_t components(const Surface& s) {
  std::vector<std::size_t> id(s.number_of_faces());
  return PMP::connected_components(s, CGAL::make_property_map(id));
}

void add_corners(const Surface& s, Surface::Face_index f, RemeshDefects& d) {
  for (auto v : CGAL::vertices_around_face(s.halfedge(f), s)) d.where.push_back(vec(s.point(v)));
}

// The changed faces and the unchanged ones whose boxes meet theirs, in face order: every
// crossing pair has a changed face (the unchanged ones are the valid input's), and its
// other face's box meets that one's, so the crossings among these are all the crossings.
std::vector<Surface::Face_index> near_changed(const Surface& s, const std::vector<Surface::Face_index>& changed) {
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, Surface::Face_index,
                                                          CGAL::Box_intersection_d::ID_EXPLICIT>;
  const auto box = [&](Surface::Face_index f) {
    return Box(PMP::face_bbox(f, s), f);
  };
  std::vector<bool> is_changed(s.number_of_faces(), false), keep(s.number_of_faces(), false);
  std::vector<Box> a, b;
  for (auto f : changed) {
    is_changed[f.idx()] = keep[f.idx()] = true;
    a.push_back(box(f));
  }
  for (auto f : s.faces())
    if (!is_changed[f.idx()]) b.push_back(box(f));
  CGAL::box_intersection_d(a.begin(), a.end(), b.begin(), b.end(),
                           [&](const Box&, const Box& other) { keep[other.handle().idx()] = true; });
  std::vector<Surface::Face_index> out;
  for (auto f : s.faces())
    if (keep[f.idx()]) out.push_back(f);
  return out;
}

}  // namespace

RemeshDefects check_remeshed(const TriangleMesh& input, const TriangleMesh& remeshed, double tolerance_mm) {
  RemeshDefects d;
  const Surface before = cgal::to_surface(input);
  const Surface after = cgal::to_surface(remeshed);
  for (auto h : after.halfedges())
    if (after.is_border(h)) ++d.border_edges;
  if (d.border_edges > 0) return d;  // the rest assumes a closed surface
  if (!(PMP::volume(after) > 0)) d.inward = true;
  d.topology_changed =
      euler_characteristic(after) != euler_characteristic(before) || components(after) != components(before);
  const auto changed_after = changed_faces(after, before), changed_before = changed_faces(before, after);
  for (auto f : changed_after)
    if (PMP::is_degenerate_triangle_face(f, after)) {
      ++d.degenerate_faces;
      add_corners(after, f, d);
    }
  // Sequential (the default): the pairs come out in the same order whatever the threads.
  std::vector<std::pair<Surface::Face_index, Surface::Face_index>> pairs;
  PMP::self_intersections(near_changed(after, changed_after), after, std::back_inserter(pairs));
  d.crossing_pairs = pairs.size();
  for (const auto& [f, g] : pairs) {
    add_corners(after, f, d);
    add_corners(after, g, d);
  }
  // Both ways: the remeshed surface may leave the input (a face spanning a gap between two
  // sheets) or leave part of it uncovered (a fin's tip or a needle collapsed away). Measured
  // between the changed parts only, the rest coinciding. The remeshed corners are not
  // sampled: the remesher projects them onto the input, so they lie on it even when they
  // land on the wrong sheet; what such a vertex does to its faces shows at their centroids.
  deviation(samples(after, changed_after, false), before, changed_before, tolerance_mm, d);
  deviation(samples(before, changed_before, true), after, changed_after, tolerance_mm, d);
  return d;
}

}  // namespace isolayer::field
