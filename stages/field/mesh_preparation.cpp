#include "mesh_preparation.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <Eigen/Geometry>
#include <numbers>
#include <numeric>

#include "cgal_surface.h"
#include "base_region.h"
#include "error.h"
#include "remesh_check.h"

namespace isolayer::field {

namespace PMP = CGAL::Polygon_mesh_processing;
using cgal::Surface;

Eigen::Matrix4d orientation_transform(const std::array<double, 3>& rotate_deg, double scale) {
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rotate_deg[2] * k, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rotate_deg[1] * k, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rotate_deg[0] * k, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = scale * R;
  return T;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Matrix4d& T) {
  TriangleMesh out = mesh;
  const Eigen::Matrix3d A = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d b = T.topRightCorner<3, 1>();
  for (Eigen::Index i = 0; i < out.V.rows(); ++i) out.V.row(i) = (A * mesh.V.row(i).transpose() + b).transpose();
  if (A.determinant() < 0) out.F.col(1).swap(out.F.col(2));  // a mirror keeps normals outward
  return out;
}

TriangleMesh cut_below(const TriangleMesh& mesh, double cut_z, const std::string& what) {
  const double lo = mesh.V.col(2).minCoeff(), hi = mesh.V.col(2).maxCoeff();
  if (!(cut_z > lo && cut_z < hi))
    throw InputError(what + ": field.cut_base_z = " + std::to_string(cut_z) + " does not cut the part (its z range is [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "] after rotation and scale)");
  Surface s = cgal::to_surface(mesh);
  // clip keeps the side the plane's normal points away from: normal -Z keeps z > cut_z.
  const cgal::Kernel::Plane_3 plane(0, 0, -1, cut_z);
  if (!PMP::clip(s, plane, CGAL::parameters::clip_volume(true)))
    throw InputError(what + ": cutting at z = " + std::to_string(cut_z) + " failed (the mesh is not a closed volume there)");
  return cgal::to_triangle_mesh(s);
}

std::vector<bool> faces_needing_remesh(const TriangleMesh& m, const RemeshOptions& o) {
  std::vector<bool> need(static_cast<std::size_t>(m.F.rows()), false);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const double area2 = (b - a).cross(c - a).norm();
    const double shortest_height = longest > 0 ? area2 / longest : 0;
    need[static_cast<std::size_t>(f)] =
        longest > o.max_edge_factor * o.target_edge || !(shortest_height > 0) || longest / shortest_height > o.max_aspect;
  }
  return need;
}

namespace {

using Primitive = CGAL::AABB_face_graph_triangle_primitive<Surface>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<cgal::Kernel, Primitive>>;

// Marks the faces of `s` whose boxes come within `radius` of a defect: both sheets where two
// come close, so that the next remeshing cannot collapse or project across them.
void protect_near(const Surface& s, const std::vector<Eigen::Vector3d>& where, double radius, std::vector<bool>& kept) {
  Tree tree(faces(s).first, faces(s).second, s);
  std::vector<Tree::Primitive_id> hits;
  for (const auto& p : where) {
    hits.clear();
    tree.all_intersected_primitives(CGAL::Bbox_3(p.x() - radius, p.y() - radius, p.z() - radius, p.x() + radius,
                                                 p.y() + radius, p.z() + radius),
                                    std::back_inserter(hits));
    for (auto f : hits) kept[f.idx()] = true;
  }
}

// Edge-connected clusters among the marked faces.
std::size_t clusters(const Surface& s, const std::vector<bool>& marked) {
  std::vector<std::size_t> parent(marked.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  const auto root = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (auto e : s.edges()) {
    const auto f = s.face(s.halfedge(e)), g = s.face(s.opposite(s.halfedge(e)));
    if (f != Surface::null_face() && g != Surface::null_face() && marked[f.idx()] && marked[g.idx()])
      parent[root(f.idx())] = root(g.idx());
  }
  std::size_t n = 0;
  for (std::size_t f = 0; f < marked.size(); ++f) n += marked[f] && root(f) == f;
  return n;
}

}  // namespace

TriangleMesh remeshed(const TriangleMesh& mesh, const RemeshOptions& o, bool everywhere, RemeshReport& report) {
  report.faces_before = static_cast<std::size_t>(mesh.F.rows());
  Surface s = cgal::to_surface(mesh);
  // Zero-area faces (collinear corners, as booleans and CAD exports leave) would stop the
  // remesher's relaxation step (CGAL 5.5 fails on a vertex with only degenerate faces).
  PMP::remove_degenerate_faces(s);
  if (s.has_garbage()) s.collect_garbage();
  report.degenerate_removed = report.faces_before - s.number_of_faces();
  const TriangleMesh clean = cgal::to_triangle_mesh(s);  // same vertex and face order as s
  std::vector<bool> need = faces_needing_remesh(clean, o);
  report.faces_needing = static_cast<std::size_t>(std::count(need.begin(), need.end(), true));
  if (everywhere) need.assign(need.size(), true);
  // Grow the selection by one ring so the remeshed region blends into the untouched one.
  std::vector<bool> region = need;
  for (auto f : s.faces()) {
    if (!need[f.idx()]) continue;
    for (auto v : CGAL::vertices_around_face(s.halfedge(f), s))
      for (auto g : CGAL::faces_around_target(s.halfedge(v), s))
        if (g != Surface::null_face()) region[g.idx()] = true;
  }
  auto sharp = s.add_property_map<Surface::Edge_index, bool>("e:sharp", false).first;
  PMP::detect_sharp_edges(s, o.sharp_angle_deg, sharp);
  // The base rim is a crease whatever its angle: where a wall meets the base at a shallow
  // angle the remesher would otherwise fold faces across it.
  const BaseRegion base = find_base(clean, o.base, "remeshing");
  for (auto e : s.edges()) {
    const auto h = s.halfedge(e);
    const auto f = s.face(h), g = s.face(s.opposite(h));
    if (f != Surface::null_face() && g != Surface::null_face() && base.face_is_base[f.idx()] != base.face_is_base[g.idx()])
      sharp[e] = true;
  }
  // Never coarser than the mesh already is: remeshing is for thin faces, not for
  // throwing resolution away.
  std::vector<double> lengths;
  for (auto e : s.edges()) lengths.push_back(std::sqrt(CGAL::squared_distance(s.point(s.source(s.halfedge(e))), s.point(s.target(s.halfedge(e))))));
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2), lengths.end());
  const double target = everywhere ? o.target_edge : std::min(o.target_edge, lengths[lengths.size() / 2]);
  report.target_edge = target;
  const double tolerance = o.tolerance.value_or(o.tolerance_factor * target);
  report.tolerance = tolerance;

  // Remesh, check, and where the check fails keep the input around the defects as it was
  // and remesh the rest again: the remesher's only guarantee is topology, so a thin wall,
  // a narrow slot or a crease below sharp_angle_deg can come out crossing itself.
  std::vector<bool> kept(region.size(), false);
  double radius = target;
  for (int attempt = 1; attempt <= o.max_attempts; ++attempt) {
    std::vector<Surface::Face_index> selected;
    for (auto f : s.faces())
      if (region[f.idx()] && !kept[f.idx()]) selected.push_back(f);
    report.faces_remeshed = selected.size();
    if (selected.empty()) break;  // everything that needs it is kept as given
    report.attempts = attempt;
    Surface r = s;  // faces, vertices and the crease map as before any remeshing
    PMP::isotropic_remeshing(selected, target, r,
                             CGAL::parameters::number_of_iterations(static_cast<unsigned>(o.iterations))
                                 .edge_is_constrained_map(r.property_map<Surface::Edge_index, bool>("e:sharp").first)
                                 .protect_constraints(false)
                                 .relax_constraints(false));
    TriangleMesh out = cgal::to_triangle_mesh(r);
    const RemeshDefects d = check_remeshed(clean, out, tolerance);
    if (attempt == 1) {
      report.first_crossing_pairs = d.crossing_pairs;
      report.first_far_points = d.far_points;
      report.first_degenerate_faces = d.degenerate_faces;
    }
    if (d.ok()) {
      report.hausdorff_mm = d.hausdorff_mm;
      report.faces_after = static_cast<std::size_t>(out.F.rows());
      for (std::size_t f = 0; f < kept.size(); ++f) report.faces_kept += kept[f] && region[f];
      std::vector<bool> kept_region(kept.size());
      for (std::size_t f = 0; f < kept.size(); ++f) kept_region[f] = kept[f] && region[f];
      report.regions_kept = clusters(s, kept_region);
      return out;
    }
    if (d.global()) break;  // open or inside out: no neighbourhood to keep explains it
    protect_near(s, d.where, radius, kept);
    radius *= 2;
  }
  // Nothing passed: the mesh as given is valid, so it is what the field is computed on.
  report.kept_input = true;
  report.faces_remeshed = 0;
  report.faces_kept = static_cast<std::size_t>(std::count(region.begin(), region.end(), true));
  report.regions_kept = clusters(s, region);
  report.faces_after = report.faces_before;
  return mesh;
}

}  // namespace isolayer::field
