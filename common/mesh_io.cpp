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

// A number token as a whole (strtod also takes "nan" and "inf", which streams refuse).
bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size();
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// CGAL's ASCII STL reader skips words it does not know, so a damaged file can read as a
// different solid (or fail without saying where). Check the grammar line by line:
// solid [name] {facet [normal x y z] / outer loop / vertex x y z (3x) / endloop / endfacet}
// endsolid [name], any number of solids.
void check_ascii_stl(const std::filesystem::path& path) {
  const std::string where = path.string() + ": ";
  std::ifstream in(path, std::ios::binary);
  enum State { Outside, InSolid, InFacet, InLoop, AfterLoop } state = Outside;
  const char* expected[] = {"'solid'", "'facet' or 'endsolid'", "'outer loop'", "'vertex' or 'endloop'", "'endfacet'"};
  std::string line;
  std::size_t number = 0, facets = 0;
  int vertices = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    if (w.empty()) continue;
    const std::string at = where + "ASCII STL syntax error on line " + std::to_string(number) + ": ";
    const auto numbers = [&](std::size_t from, bool finite) {
      if (w.size() != from + 3) throw InputError(at + "'" + w[0] + "' needs three numbers");
      for (std::size_t k = from; k < w.size(); ++k) {
        double v = 0;
        if (!parse_number(w[k], v)) throw InputError(at + "'" + w[k] + "' is not a number");
        if (finite && !std::isfinite(v))
          throw InputError(where + "non-finite coordinate " + number_text(v) + " on line " + std::to_string(number));
      }
    };
    const std::string& k = w[0];
    if (state == Outside && k == "solid") {
      state = InSolid;
    } else if (state == InSolid && k == "endsolid") {
      state = Outside;
    } else if (state == InSolid && k == "facet") {
      if (w.size() > 1) {
        if (w[1] != "normal") throw InputError(at + "expected 'normal' after 'facet', found '" + w[1] + "'");
        numbers(2, false);  // normals are not used; exporters write nan for degenerate faces
      }
      state = InFacet;
    } else if (state == InFacet && k == "outer" && w.size() == 2 && w[1] == "loop") {
      state = InLoop;
      vertices = 0;
    } else if (state == InLoop && k == "vertex") {
      numbers(1, true);
      ++vertices;
    } else if (state == InLoop && k == "endloop" && w.size() == 1) {
      if (vertices != 3)
        throw InputError(where + "not a triangle mesh: the facet ending on line " + std::to_string(number) + " has " +
                         std::to_string(vertices) + " vertices");
      state = AfterLoop;
    } else if (state == AfterLoop && k == "endfacet" && w.size() == 1) {
      state = InSolid;
      ++facets;
    } else {
      throw InputError(at + "expected " + expected[state] + ", found '" + line.substr(line.find_first_not_of(" \t"), 40) +
                       "'");
    }
  }
  if (state != Outside)
    throw InputError(where + "truncated ASCII STL: it ends on line " + std::to_string(number) + " before 'endsolid'");
}

// A binary STL says how many faces it holds; CGAL's reader trusts it, so check the size
// first, and the coordinates: CGAL merges equal points through a std::map, where a NaN
// compares equal to other points and silently disappears. ASCII STL ("solid" followed by
// text) is checked by check_ascii_stl.
void check_stl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, 84);
  const auto got = in.gcount();
  const auto size = std::filesystem::file_size(path);
  std::string start(header, header + got);
  const std::size_t first = start.find_first_not_of(" \t\r\n");  // CGAL skips leading white space too
  const bool says_ascii = first != std::string::npos && start.compare(first, 5, "solid") == 0;
  const bool text = std::all_of(start.begin(), start.end(), [](unsigned char c) {
    return c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127);
  });
  if (got < 84) {
    if (!says_ascii) throw InputError(path.string() + ": truncated binary STL (" + std::to_string(size) + " bytes)");
    check_ascii_stl(path);
    return;
  }
  std::uint32_t faces = 0;
  std::memcpy(&faces, header + 80, 4);
  const std::uint64_t expected = 84 + 50ull * faces;
  if (expected != size) {
    if (says_ascii && text) {
      check_ascii_stl(path);
      return;
    }
    throw InputError(path.string() + ": " + (size < expected ? "truncated binary STL: " : "binary STL ") + "header says " +
                     std::to_string(faces) + " faces (" + std::to_string(expected) + " bytes) but the file has " +
                     std::to_string(size) + " bytes");
  }
  // A binary STL even if its header starts with "solid".
  char record[50];
  for (std::uint32_t f = 0; f < faces && in.read(record, 50); ++f) {
    float xyz[9];
    std::memcpy(xyz, record + 12, sizeof xyz);  // after the normal
    for (float v : xyz)
      if (!std::isfinite(v))
        throw InputError(path.string() + ": non-finite coordinate " + number_text(v) + " in face " + std::to_string(f));
  }
}

// CGAL's OBJ reader gives up without saying why (on "nan", on 'l' elements, on a file
// with no faces...); find the first problem for the message, or "" if none is seen.
std::string obj_problem(const std::filesystem::path& path) {
  static const std::set<std::string> known = {
      "v", "vt", "vn", "f", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech", "d_interp",
      "mtllib", "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg", "step", "bmat", "con", "curv",
      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "surf_1", "q0_1", "q1_1", "curv2d_1", "surf_2",
      "q0_2", "q1_2", "curv2d_2", "bsp", "bzp", "cdc", "cdp", "res"};
  std::ifstream in(path, std::ios::binary);
  std::string line, unsupported;
  std::size_t number = 0, vertices = 0, faces = 0, lines = 0;
  long largest = 0, largest_line = 0;  // the largest vertex number a face refers to
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    const std::string on = " on line " + std::to_string(number);
    if (key == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string t;
        double v = 0;
        if (!(words >> t)) return "vertex " + std::to_string(vertices) + on + " has fewer than 3 coordinates";
        if (!parse_number(t, v)) return "'" + t + "'" + on + " is not a number";
        if (!std::isfinite(v))
          return "non-finite coordinate " + number_text(v) + " at vertex " + std::to_string(vertices) + on;
      }
      ++vertices;
    } else if (key == "f") {
      ++faces;
      for (std::string t; words >> t;) {
        const long i = std::strtol(t.c_str(), nullptr, 10);  // "7", "7/1" or "7/1/3"
        if (i > largest) largest = i, largest_line = static_cast<long>(number);
      }
    } else if (key == "l") {
      ++lines;
    } else if (!known.count(key) && unsupported.empty()) {
      unsupported = "unsupported OBJ element '" + key + "'" + on;
    }
  }
  if (faces == 0)
    return "not a triangle mesh: no faces, only " + std::to_string(vertices) + " vertices" +
           (lines ? " and " + std::to_string(lines) + " line elements ('l')" : std::string());
  if (largest > static_cast<long>(vertices))
    return "the face on line " + std::to_string(largest_line) + " refers to vertex " + std::to_string(largest) +
           " of " + std::to_string(vertices);
  if (lines) return "line elements ('l') are not supported in a solid";
  return unsupported;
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
  if (ext == ".stl") check_stl(path);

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
