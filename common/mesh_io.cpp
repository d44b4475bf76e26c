#include "mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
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
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "cgal_surface.h"
#include "error.h"
#include "log.h"

namespace isolayer {
namespace {

using cgal::Point;
using cgal::Surface;
using cgal::to_surface;
using cgal::to_triangle_mesh;
namespace PMP = CGAL::Polygon_mesh_processing;
using Polygon = std::vector<std::size_t>;

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void check_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(name + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(name + ": is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot be read (permission denied?)");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(name + ": is empty");
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off")
    throw InputError(name + ": unknown mesh format '" + ext + "' (expected .stl, .obj, .ply or .off)");
}

// A binary STL says how many faces it holds; CGAL's reader trusts it, so check the size
// first. ASCII STL ("solid" followed by text) is left to the reader.
void check_binary_stl_size(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, 84);
  const auto got = in.gcount();
  const auto size = std::filesystem::file_size(path);
  std::string start(header, header + std::min<std::streamsize>(got, 80));
  const bool says_ascii = start.rfind("solid", 0) == 0;
  if (got < 84) {
    if (!says_ascii) throw InputError(path.string() + ": truncated binary STL (" + std::to_string(size) + " bytes)");
    return;
  }
  std::uint32_t faces = 0;
  std::memcpy(&faces, header + 80, 4);
  const std::uint64_t expected = 84 + 50ull * faces;
  if (expected == size) return;  // a binary STL even if its header starts with "solid"
  if (says_ascii) {
    // Text STL: the rest must look like text.
    const bool text = std::all_of(start.begin(), start.end(), [](unsigned char c) { return c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127); });
    if (text) return;
  }
  throw InputError(path.string() + ": binary STL header says " + std::to_string(faces) + " faces (" +
                   std::to_string(expected) + " bytes) but the file has " + std::to_string(size) + " bytes");
}

struct OrientationProblems : PMP::Default_orientation_visitor {
  std::string first;
  const std::vector<Point>* points = nullptr;
  std::string at(std::size_t v) const {
    const Point& p = (*points)[v];
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", p.x(), p.y(), p.z());
    return buf;
  }
  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t n) {
    if (first.empty())
      first = "non-manifold edge " + at(a) + "-" + at(b) + " shared by " + std::to_string(n) + " faces";
  }
  void non_manifold_vertex(std::size_t v, std::size_t cycles) {
    if (first.empty())
      first = "non-manifold vertex at " + at(v) + " (" + std::to_string(cycles) + " separate fans of faces meet there)";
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
  if (PMP::does_self_intersect(s)) throw InputError(where + "self-intersecting: faces cross each other");
  const CGAL::Bbox_3 box = PMP::bbox(s);
  const double diag = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                CGAL::square(box.zmax() - box.zmin()));
  const double volume = PMP::volume(s);
  if (!(std::abs(volume) > 1e-9 * diag * diag * diag)) throw InputError(where + "zero volume: the surface encloses nothing");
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
  if (ext == ".stl") check_binary_stl_size(path);

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path.string(), points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) throw InputError(where + "not a readable " + ext.substr(1) + " mesh (syntax error or unsupported content)");
  if (polygons.empty()) throw InputError(where + "contains no faces");
  LoadedMesh out;
  MeshReadReport& r = out.report;
  r.input_points = points.size();
  r.input_polygons = polygons.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw InputError(where + "non-finite coordinate at vertex " + std::to_string(i));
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
  if (polygons.empty()) throw InputError(where + "only degenerate faces: nothing is left after removing them");

  OrientationProblems problems;
  problems.points = &points;
  const bool manifold = PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(problems));
  if (!manifold || !problems.first.empty())
    throw InputError(where + (problems.first.empty() ? std::string("not manifold") : problems.first));

  Surface s;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, s);
  if (!CGAL::is_triangle_mesh(s)) {
    for (auto f : s.faces())
      if (CGAL::halfedges_around_face(s.halfedge(f), s).size() > 3) ++r.triangulated_polygons;
    if (!PMP::triangulate_faces(s)) throw InputError(where + "a polygon could not be triangulated");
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
