#include "mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cgal_surface.h"
#include "error.h"
#include "log.h"
#include "mesh_file_checks.h"

namespace isolayer {
namespace {

using cgal::Point;
using cgal::Surface;
using cgal::to_surface;
using cgal::to_triangle_mesh;
namespace PMP = CGAL::Polygon_mesh_processing;
using Polygon = std::vector<std::size_t>;

// Coordinates beyond this are refused: 1000 km. Past it a float STL cannot tell a
// millimetre from the next (float32 steps are 64 mm at 1e9), so a part that far out has
// lost its shape already; no build volume comes near it.
constexpr double kMaxCoordinateMm = 1e9;

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void check_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec)))
      throw InputError(name + ": no such file (a symbolic link to " + std::filesystem::read_symlink(path, ec).string() +
                       ", which does not exist)");
    throw InputError(name + ": no such file");
  }
  if (std::filesystem::is_directory(path, ec)) throw InputError(name + ": is a directory, not a mesh file");
  // Before opening: opening a FIFO would wait for a writer, and the readers seek anyway.
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(name + ": cannot be read: not a regular file (a FIFO, socket or device)");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot be read: " + (errno ? std::strerror(errno) : "open failed"));
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(name + ": is empty");
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off")
    throw InputError(name + (ext.empty() ? std::string(": no file extension") : ": unknown mesh format '" + ext + "'") +
                     " (expected .stl, .obj, .ply or .off)");
}

struct OrientationProblems : PMP::Default_orientation_visitor {
  std::string* first = nullptr;  // the first problem seen
  const std::vector<Point>* points = nullptr;
  std::string at(std::size_t v) const {
    const Point& p = (*points)[v];
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", p.x(), p.y(), p.z());
    return buf;
  }
  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t n) {
    if (first->empty())
      *first = "non-manifold edge " + at(a) + "-" + at(b) + " shared by " + std::to_string(n) + " faces";
  }
  void non_manifold_vertex(std::size_t v, std::size_t cycles) {
    if (first->empty())
      *first = "non-manifold vertex at " + at(v) + " (" + std::to_string(cycles) + " separate fans of faces meet there)";
  }
};

// The checks every solid must pass, on a CGAL surface; returns false if it faced inwards
// (after turning it outwards).
bool check_surface(Surface& s, const std::string& where, MeshReadReport& report) {
  std::size_t border = 0;
  for (auto h : s.halfedges())
    if (s.is_border(h)) ++border;
  if (border > 0)
    throw InputError(where + "not closed: " + std::to_string(border) + " border edges (the surface has holes)");
  auto component = s.add_property_map<Surface::Face_index, std::size_t>("f:component", 0).first;
  const std::size_t components = PMP::connected_components(s, component);
  if (components != 1)
    throw InputError(where + std::to_string(components) + " connected components: expected one body");
  const CGAL::Bbox_3 box = PMP::bbox(s);
  const double diag = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                CGAL::square(box.zmax() - box.zmin()));
  const double volume = PMP::volume(s);
  if (!(std::abs(volume) > 1e-9 * diag * diag * diag)) throw InputError(where + "zero volume: the surface encloses nothing");
  // After the volume: a flat sheet whose two sides coincide also self-intersects, but
  // "zero volume" says what is wrong with it.
  if (PMP::does_self_intersect(s)) throw InputError(where + "self-intersecting: faces cross each other");
  bool reoriented = false;
  if (!PMP::is_outward_oriented(s)) {
    PMP::reverse_face_orientations(s);
    reoriented = true;
  }
  report.volume_mm3 = std::abs(volume);
  const long euler = static_cast<long>(s.number_of_vertices()) - static_cast<long>(s.number_of_edges()) +
                     static_cast<long>(s.number_of_faces());
  report.genus = static_cast<int>((2 - euler) / 2);
  return reoriented;
}

}  // namespace

LoadedMesh read_solid(const std::filesystem::path& path) {
  check_file(path);
  const std::string name = path.string();
  const std::string where = name + ": ";
  const std::string ext = lower_extension(path);
  check_mesh_file(path, ext);

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path.string(), points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) {
    const std::string problem = ext == ".obj" ? obj_problem(path) : std::string();
    if (!problem.empty()) throw InputError(where + problem);
    throw InputError(where + "not a readable " + ext.substr(1) +
                     " mesh (syntax error, truncated file or unsupported content)");
  }
  if (polygons.empty()) throw InputError(where + "contains no faces");
  LoadedMesh out;
  MeshReadReport& r = out.report;
  r.input_points = points.size();
  r.input_polygons = polygons.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw InputError(where + "non-finite coordinate at vertex " + std::to_string(i));
    for (double c : {p.x(), p.y(), p.z()})
      if (std::abs(c) > kMaxCoordinateMm) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "coordinate %g is beyond ±%g mm at vertex %zu: no part is that large or that far "
                      "out (a wrong unit, or a broken export)", c, kMaxCoordinateMm, i);
        throw InputError(where + msg);
      }
  }
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw InputError(where + "not a triangle mesh: face " + std::to_string(f) + " has " +
                       std::to_string(polygons[f].size()) + " vertices");
    for (auto v : polygons[f])
      if (v >= points.size()) throw InputError(where + "face " + std::to_string(f) + " refers to a missing vertex");
  }

  PMP::repair_polygon_soup(points, polygons);
  r.merged_points = r.input_points - std::min(r.input_points, points.size());
  r.removed_polygons = r.input_polygons - std::min(r.input_polygons, polygons.size());
  if (polygons.empty())
    throw InputError(where + "zero volume: only degenerate faces (nothing is left after removing them)");

  std::string first_problem;
  OrientationProblems problems;
  problems.points = &points;
  problems.first = &first_problem;  // orient_polygon_soup works on a copy of the visitor
  const bool manifold = PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(problems));
  if (!manifold || !first_problem.empty())
    throw InputError(where + (first_problem.empty() ? std::string("not manifold") : first_problem));

  Surface s;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, s);
  if (!CGAL::is_triangle_mesh(s)) {
    for (auto f : s.faces())
      if (CGAL::halfedges_around_face(s.halfedge(f), s).size() > 3) ++r.triangulated_polygons;
    if (!PMP::triangulate_faces(s)) throw InputError(where + "a polygon could not be triangulated");
    // A polygon with three corners in a line can triangulate into a broken mesh (a face
    // folded onto its neighbour), on which the checks below never end: found by fuzzing.
    if (!CGAL::is_valid_polygon_mesh(s) || !CGAL::is_triangle_mesh(s))
      throw InputError(where + "a polygon could not be triangulated (it is degenerate: corners in a line)");
    r.notes.push_back("triangulated " + std::to_string(r.triangulated_polygons) + " polygons of more than 3 vertices");
  }
  r.reoriented = check_surface(s, where, r);
  if (r.merged_points) r.notes.push_back("merged " + std::to_string(r.merged_points) + " duplicate or unused points");
  if (r.removed_polygons) r.notes.push_back("removed " + std::to_string(r.removed_polygons) + " degenerate or duplicate faces");
  if (r.reoriented) r.notes.push_back("the surface faced inwards: reoriented outwards");
  for (const auto& n : r.notes) log_line(name + ": " + n);
  out.mesh = to_triangle_mesh(s);
  return out;
}

void check_solid(const TriangleMesh& mesh, const std::string& what) {
  const std::string where = what + ": ";
  Surface s;
  try {
    s = to_surface(mesh);
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  MeshReadReport r;
  if (check_surface(s, where, r)) throw InputError(where + "the surface faces inwards");
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& m) {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) points.emplace_back(m.V(i, 0), m.V(i, 1), m.V(i, 2));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    polygons.push_back({static_cast<std::size_t>(m.F(f, 0)), static_cast<std::size_t>(m.F(f, 1)),
                        static_cast<std::size_t>(m.F(f, 2))});
  const bool binary = lower_extension(path) == ".stl";
  if (!CGAL::IO::write_polygon_soup(path.string(), points, polygons,
                                    CGAL::parameters::use_binary_mode(binary).stream_precision(17)))
    throw std::runtime_error(path.string() + ": cannot be written");
}

}  // namespace isolayer
