// Bad-input cases of the mesh reader (issue: foundation): each gives exit status 2, one
// line naming the file and the problem, and no artefact. The bad files are written here
// byte for byte; at the end, the inputs that must be accepted (repaired where needed).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "cli.h"
#include "error.h"
#include "mesh_io.h"
#include "shapes.h"

using namespace isolayer;
namespace fs = std::filesystem;

namespace {

// A polygon soup written out by hand in each format (zero-based indices here).
using Points = std::vector<std::array<double, 3>>;
using Polygons = std::vector<std::vector<int>>;

struct Soup {
  Points points;
  Polygons polygons;
};

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// "x y z", exactly; "nan", "inf" and "-inf" for the non-finite ones.
std::string xyz(const std::array<double, 3>& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", p[0], p[1], p[2]);
  return buf;
}

std::string obj_text(const Soup& s) {
  std::string t = "# isolayer test mesh\n";
  for (const auto& p : s.points) t.append("v ").append(xyz(p)).append("\n");
  for (const auto& f : s.polygons) {
    t += "f";
    for (int v : f) t.append(" ").append(std::to_string(v + 1));
    t += "\n";
  }
  return t;
}

std::string off_text(const Soup& s) {
  std::string t = "OFF\n" + std::to_string(s.points.size()) + " " + std::to_string(s.polygons.size()) + " 0\n";
  for (const auto& p : s.points) t.append(xyz(p)).append("\n");
  for (const auto& f : s.polygons) {
    t += std::to_string(f.size());
    for (int v : f) t.append(" ").append(std::to_string(v));
    t += "\n";
  }
  return t;
}

std::string ply_text(const Soup& s) {
  std::string t = "ply\nformat ascii 1.0\ncomment isolayer test mesh\nelement vertex " + std::to_string(s.points.size()) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(s.polygons.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : s.points) t.append(xyz(p)).append("\n");
  for (const auto& f : s.polygons) {
    t += std::to_string(f.size());
    for (int v : f) t.append(" ").append(std::to_string(v));
    t += "\n";
  }
  return t;
}

// ASCII STL: one "facet" per polygon (an STL facet should have three vertices; more is a
// bad file). Normals are written as 0 0 0, which readers ignore.
std::string ascii_stl_text(const Soup& s) {
  std::string t = "solid test\n";
  for (const auto& f : s.polygons) {
    t += "  facet normal 0 0 0\n    outer loop\n";
    for (int v : f) {
      t.append("      vertex ").append(xyz(s.points[static_cast<std::size_t>(v)])).append("\n");
    }
    t += "    endloop\n  endfacet\n";
  }
  return t + "endsolid test\n";
}

template <class T>
void append(std::string& bytes, T value) {  // little-endian, as on every machine we build for
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  bytes.append(b, sizeof(T));
}

// Binary STL: 80-byte header, face count (by default the true one), 50 bytes a triangle.
std::string binary_stl_bytes(const Soup& s, const std::string& header = "isolayer test binary STL",
                             std::int64_t face_count = -1) {
  std::string b = header;
  b.resize(80, ' ');
  append<std::uint32_t>(b, static_cast<std::uint32_t>(face_count < 0 ? static_cast<std::int64_t>(s.polygons.size())
                                                                     : face_count));
  for (const auto& f : s.polygons) {
    for (int k = 0; k < 3; ++k) append<float>(b, 0.0f);  // normal
    for (int v : f)
      for (double c : s.points[static_cast<std::size_t>(v)]) append<float>(b, static_cast<float>(c));
    append<std::uint16_t>(b, 0);  // attribute byte count
  }
  return b;
}

// A box [0,10]×[0,10]×[0,5] with outward faces, as six quads (in order: bottom, top, y = 0,
// x = 10, y = 10, x = 0).
Soup quad_box(double sx = 10, double sy = 10, double sz = 5) {
  return {{{0, 0, 0}, {sx, 0, 0}, {sx, sy, 0}, {0, sy, 0}, {0, 0, sz}, {sx, 0, sz}, {sx, sy, sz}, {0, sy, sz}},
          {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
}

// Every polygon split into a fan of triangles: face 2k and 2k+1 of a quad_box() are one side.
Soup triangulated(const Soup& s) {
  Soup t{s.points, {}};
  for (const auto& f : s.polygons)
    for (std::size_t k = 1; k + 1 < f.size(); ++k) t.polygons.push_back({f[0], f[k], f[k + 1]});
  return t;
}

Soup box(double sx = 10, double sy = 10, double sz = 5) { return triangulated(quad_box(sx, sy, sz)); }

Soup soup(const TriangleMesh& m) {
  Soup s;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) s.points.push_back({m.V(i, 0), m.V(i, 1), m.V(i, 2)});
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) s.polygons.push_back({m.F(f, 0), m.F(f, 1), m.F(f, 2)});
  return s;
}

Soup moved(Soup s, double dx, double dy, double dz) {
  for (auto& p : s.points) p = {p[0] + dx, p[1] + dy, p[2] + dz};
  return s;
}

// Both soups in one file (their points are not shared, but readers merge equal points).
Soup together(const Soup& a, const Soup& b) {
  Soup s = a;
  const int n = static_cast<int>(a.points.size());
  s.points.insert(s.points.end(), b.points.begin(), b.points.end());
  for (auto f : b.polygons) {
    for (int& v : f) v += n;
    s.polygons.push_back(f);
  }
  return s;
}

Soup reversed(Soup s) {
  for (auto& f : s.polygons) std::reverse(f.begin(), f.end());
  return s;
}

// A closed tetrahedron: corner o and o + size along each axis; sign -1 mirrors it through o
// (and so turns its faces inwards).
Soup tetrahedron(std::array<double, 3> o, double size, double sign = 1) {
  const double d = sign * size;
  Soup s{{o, {o[0] + d, o[1], o[2]}, {o[0], o[1] + d, o[2]}, {o[0], o[1], o[2] + d}},
         {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  return s;
}

int lines_in(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

fs::path field_output(const fs::path& out_dir) { return out_dir / "field.h5"; }

// Runs isolayer-field on `input` and checks the bad-input contract: exit status 2, exactly
// one line on stderr naming the file and containing `phrase`, nothing left in the output
// directory and nothing new next to the input. Returns the stderr line.
std::string expect_rejected(const fs::path& input, const std::string& phrase) {
  SCOPED_TRACE("input " + input.string());
  const fs::path out_dir = test::temp_dir("out");
  const auto before = test::files_in(input.parent_path());
  const test::Run r = test::run_program("isolayer-field", {input.string(), "-o", field_output(out_dir).string()});
  EXPECT_EQ(r.status, kExitBadInput) << r.err;
  EXPECT_EQ(lines_in(r.err), 1) << "stderr:\n" << r.err;
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
  EXPECT_EQ(r.err.rfind("isolayer-field: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(input.string()), std::string::npos) << "the message does not name the file: " << r.err;
  EXPECT_NE(r.err.find(phrase), std::string::npos) << "expected \"" << phrase << "\" in: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(test::files_in(out_dir), std::vector<std::string>{}) << "left behind in the output directory";
  EXPECT_EQ(test::files_in(input.parent_path()), before) << "left behind next to the input";
  return r.err;
}

// A file in a fresh directory, written byte for byte.
fs::path bad_file(const std::string& name, const std::string& bytes) {
  const fs::path p = test::temp_dir("in") / name;
  test::write_text(p, bytes);
  return p;
}

// Runs isolayer-field and checks the good-input contract: exit 0 and a field.h5. Returns stderr.
std::string expect_accepted(const fs::path& input) {
  SCOPED_TRACE("input " + input.string());
  const fs::path out_dir = test::temp_dir("out");
  const test::Run r = test::run_program("isolayer-field", {input.string(), "-o", field_output(out_dir).string()});
  EXPECT_EQ(r.status, kExitOk) << r.err;
  EXPECT_EQ(test::files_in(out_dir), std::vector<std::string>({"field.h5", "field.xmf"}));
  return r.err;
}

// The message read_solid throws for `input` (an InputError), or a failure.
std::string read_error(const fs::path& input) {
  try {
    (void)read_solid(input);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << input << " was accepted";
  return "";
}

}  // namespace

TEST(MeshValidation, ReadsAGoodClosedBox) {
  const auto dir = test::temp_dir("box");
  write_mesh(dir / "box.obj", test::box(0, 0, 0, 10, 10, 5));
  const LoadedMesh m = read_solid(dir / "box.obj");
  EXPECT_EQ(m.mesh.F.rows(), 12);
  EXPECT_NEAR(m.report.volume_mm3, 500.0, 1e-9);
  EXPECT_FALSE(m.report.reoriented);
}

// --- The file itself ---------------------------------------------------------------------

TEST(MeshValidation, EmptyFile) {
  for (const char* name : {"empty.stl", "empty.obj", "empty.ply", "empty.off"}) expect_rejected(bad_file(name, ""), "is empty");
}

TEST(MeshValidation, MissingFile) {
  expect_rejected(test::temp_dir("in") / "nothing-here.stl", "no such file");
}

TEST(MeshValidation, DanglingSymlink) {
  const fs::path dir = test::temp_dir("in");
  fs::create_symlink(dir / "gone.stl", dir / "link.stl");
  const std::string err = expect_rejected(dir / "link.stl", "no such file");
  EXPECT_NE(err.find("symbolic link"), std::string::npos) << err;
}

TEST(MeshValidation, DirectoryInsteadOfAFile) {
  const fs::path dir = test::temp_dir("in") / "part.stl";
  fs::create_directory(dir);
  expect_rejected(dir, "is a directory");
}

// Permission bits: root (which these tests usually run as, in a container) reads any file
// whatever its mode, so there the case cannot be made and is skipped rather than faked. The
// socket test below covers "cannot be read" for root too.
TEST(MeshValidation, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: chmod 000 does not stop root from reading a file";
  const fs::path p = bad_file("locked.stl", binary_stl_bytes(box()));
  fs::permissions(p, fs::perms::none);
  expect_rejected(p, "cannot be read");
  fs::permissions(p, fs::perms::owner_all);
}

// A Unix-domain socket named like a mesh: open(2) fails on it for every user, root included.
TEST(MeshValidation, SocketCannotBeRead) {
  const fs::path p = test::temp_dir("in") / "socket.stl";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(p.string().size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, p.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  expect_rejected(p, "cannot be read");
  ::close(fd);
}

// A FIFO: opening it for reading would wait for a writer forever; the reader must refuse it
// before opening. Run under timeout(1) so a regression fails instead of hanging the suite.
TEST(MeshValidation, FifoIsRefusedWithoutWaiting) {
  const fs::path dir = test::temp_dir("in");
  const fs::path p = dir / "pipe.stl";
  ASSERT_EQ(::mkfifo(p.c_str(), 0644), 0) << std::strerror(errno);
  const fs::path out_dir = test::temp_dir("out");
  const fs::path err_file = test::temp_dir("run") / "stderr";
  const std::string cmd = "timeout 60 '" + std::string(ISOLAYER_BIN_DIR) + "/isolayer-field' '" + p.string() + "' -o '" +
                          field_output(out_dir).string() + "' 2>'" + err_file.string() + "' </dev/null >/dev/null";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), kExitBadInput) << "124 means it hung on the FIFO";
  const std::string err = test::read_text(err_file);
  EXPECT_EQ(lines_in(err), 1) << err;
  EXPECT_NE(err.find(p.string() + ": cannot be read"), std::string::npos) << err;
  EXPECT_TRUE(test::files_in(out_dir).empty());
}

TEST(MeshValidation, UnknownExtension) {
  expect_rejected(bad_file("box.xyz", obj_text(box())), "unknown mesh format '.xyz'");
  expect_rejected(bad_file("box", obj_text(box())), "no file extension");
}

// --- Not a triangle mesh ---------------------------------------------------------------

TEST(MeshValidation, ObjWithOnlyLineElements) {
  std::string text = obj_text({box().points, {}});
  text += "l 1 2\nl 2 3 4\nl 4 1\n";
  expect_rejected(bad_file("wire.obj", text), "not a triangle mesh: no faces");
}

TEST(MeshValidation, ObjWithTwoVertexFaces) {
  Soup s = box();
  s.polygons = {{0, 1}, {1, 2}, {2, 3}};
  expect_rejected(bad_file("pairs.obj", obj_text(s)), "not a triangle mesh: face 0 has 2 vertices");
}

TEST(MeshValidation, ObjWithNoFaces) {
  expect_rejected(bad_file("points.obj", obj_text({box().points, {}})), "no faces");
}

TEST(MeshValidation, ObjLineElementsBesideFacesAreNamed) {
  expect_rejected(bad_file("edges.obj", obj_text(box()) + "l 1 2\n"), "line elements ('l')");
}

TEST(MeshValidation, ObjFaceReferringToAMissingVertex) {
  expect_rejected(bad_file("index.obj", obj_text(box()) + "f 1 2 99\n"), "refers to vertex 99 of 8");
}

TEST(MeshValidation, AsciiStlFacetWithFourVertices) {
  expect_rejected(bad_file("quad.stl", ascii_stl_text(quad_box())), "not a triangle mesh");
}

// --- Non-finite coordinates --------------------------------------------------------------

TEST(MeshValidation, ObjWithNaN) {
  Soup s = box();
  s.points[6][0] = kNaN;
  const std::string text = obj_text(s);
  ASSERT_NE(text.find("v nan 10 5"), std::string::npos) << text;
  expect_rejected(bad_file("nan.obj", text), "non-finite coordinate nan at vertex 6");
}

TEST(MeshValidation, ObjWithInfinity) {
  Soup s = box();
  s.points[3][1] = kInf;
  s.points[5][2] = -kInf;
  expect_rejected(bad_file("inf.obj", obj_text(s)), "non-finite coordinate inf at vertex 3");
}

TEST(MeshValidation, ObjWithOverflowingNumber) {
  std::string text = obj_text(box());
  text.replace(text.find("v 10 10 5"), 9, "v 10 1e999 5");
  expect_rejected(bad_file("huge.obj", text), "non-finite");
}

TEST(MeshValidation, BinaryStlWithNaN) {
  Soup s = box();
  s.points[1][0] = kNaN;
  expect_rejected(bad_file("nan.stl", binary_stl_bytes(s)), "non-finite coordinate nan");
}

// CGAL's STL reader merges equal points through a std::map, where a NaN compares equal to
// other points: depending on where it is, the NaN used to vanish into another vertex and
// the box was accepted. Every coordinate of every vertex, through the reader itself.
TEST(MeshValidation, BinaryStlWithNaNAnywhere) {
  const fs::path dir = test::temp_dir("in");
  for (std::size_t v = 0; v < 8; ++v)
    for (std::size_t c = 0; c < 3; ++c)
      for (double bad : {kNaN, kInf}) {
        Soup s = box();
        s.points[v][c] = bad;
        char name[32];
        std::snprintf(name, sizeof name, "v%zuc%zu%s.stl", v, c, std::isnan(bad) ? "nan" : "inf");
        const fs::path p = dir / name;
        test::write_text(p, binary_stl_bytes(s));
        const std::string e = read_error(p);
        EXPECT_NE(e.find("non-finite"), std::string::npos) << p << ": " << e;
      }
}

TEST(MeshValidation, AsciiStlWithNaN) {
  Soup s = box();
  s.points[2][2] = kNaN;
  expect_rejected(bad_file("nan.stl", ascii_stl_text(s)), "non-finite coordinate nan");
}

// --- Topology --------------------------------------------------------------------------

TEST(MeshValidation, OpenBoxWithOneSideRemoved) {
  Soup s = box();
  s.polygons.erase(s.polygons.begin() + 2, s.polygons.begin() + 4);  // the top
  expect_rejected(bad_file("open.obj", obj_text(s)), "not closed: 4 border edges");
}

TEST(MeshValidation, MeshWithAHole) {
  Soup s = soup(test::cylinder(10, 20, 32, 8));
  s.polygons.erase(s.polygons.begin() + static_cast<long>(s.polygons.size() / 2));  // one triangle of the wall
  expect_rejected(bad_file("holed.stl", binary_stl_bytes(s)), "not closed: 3 border edges");
}

TEST(MeshValidation, NonManifoldEdgeOfTwoBoxes) {
  // Two boxes touching along the vertical edge x = y = 10: four faces on one edge.
  const Soup s = together(box(), moved(box(), 10, 10, 0));
  const std::string err = expect_rejected(bad_file("edge.obj", obj_text(s)), "non-manifold edge (10, 10, ");
  EXPECT_NE(err.find("shared by 4 faces"), std::string::npos) << err;
}

TEST(MeshValidation, NonManifoldEdgeOfAFin) {
  // A closed box with one triangle standing out from its bottom edge y = 0, z = 0.
  Soup s = box();
  s.points.push_back({5, -5, -5});
  s.polygons.push_back({0, 1, 8});
  expect_rejected(bad_file("fin.obj", obj_text(s)), "shared by 3 faces");
}

TEST(MeshValidation, NonManifoldEdgeOfTwoTetrahedra) {
  // Two tetrahedra sharing their edge on the x axis: the second is the first turned half a
  // turn about that axis.
  Soup b = tetrahedron({0, 0, 0}, 10);
  for (auto& p : b.points) p = {p[0], -p[1], -p[2]};
  expect_rejected(bad_file("tets.off", off_text(together(tetrahedron({0, 0, 0}, 10), b))), "non-manifold edge");
}

TEST(MeshValidation, NonManifoldVertexOfTwoTetrahedra) {
  // Two closed tetrahedra touching at the origin only.
  const Soup s = together(tetrahedron({0, 0, 0}, 10), reversed(tetrahedron({0, 0, 0}, 10, -1)));
  expect_rejected(bad_file("bowtie.obj", obj_text(s)), "non-manifold vertex at (0, 0, 0)");
}

TEST(MeshValidation, NonManifoldVertexOfTwoBoxes) {
  expect_rejected(bad_file("corner.stl", binary_stl_bytes(together(box(), moved(box(), 10, 10, 5)))),
                  "non-manifold vertex at (10, 10, 5)");
}

TEST(MeshValidation, SelfIntersectingSingleBody) {
  // One body: the top corner (10, 10, 5) pushed down through the bottom face.
  Soup s = box();
  s.points[6] = {3, 3, -4};
  expect_rejected(bad_file("pushed.obj", obj_text(s)), "self-intersecting");
}

TEST(MeshValidation, OverlappingBoxesAreTwoComponents) {
  // Two boxes that cross each other but were never united: the reader says so by the count
  // of bodies, which is checked before self-intersection.
  const Soup s = together(box(), moved(box(), 5, 5, 2));
  expect_rejected(bad_file("overlap.stl", binary_stl_bytes(s)), "2 connected components");
}

TEST(MeshValidation, TwoBodiesApart) {
  expect_rejected(bad_file("two.obj", obj_text(together(box(), moved(box(), 20, 0, 0)))), "2 connected components");
  const Soup three = together(together(box(), moved(box(), 20, 0, 0)), moved(box(), 0, 20, 0));
  expect_rejected(bad_file("three.ply", ply_text(three)), "3 connected components");
}

// --- Zero volume ---------------------------------------------------------------------------

TEST(MeshValidation, FlatPillow) {
  // A square whose two sides coincide: closed and manifold (the diagonals differ), no volume.
  const Soup s{{{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}}, {{0, 1, 2}, {0, 2, 3}, {1, 0, 3}, {1, 3, 2}}};
  expect_rejected(bad_file("pillow.obj", obj_text(s)), "zero volume");
}

TEST(MeshValidation, DegenerateFacesOnly) {
  const Soup s{{{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}}, {{0, 0, 1}, {1, 2, 2}, {3, 3, 3}}};
  expect_rejected(bad_file("degenerate.obj", obj_text(s)), "zero volume");
}

TEST(MeshValidation, CollinearFacesOnly) {
  const Soup s{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {{0, 1, 2}, {1, 2, 3}, {0, 2, 3}, {0, 1, 3}}};
  expect_rejected(bad_file("line.obj", obj_text(s)), "zero volume");
}

TEST(MeshValidation, NearlyFlatTetrahedron) {
  // Closed, manifold and not self-intersecting, but 1e-9 mm high on a 10 mm base.
  Soup s = tetrahedron({0, 0, 0}, 10);
  s.points[3][2] = 1e-9;
  expect_rejected(bad_file("flat.obj", obj_text(s)), "zero volume");
}

// --- Damaged STL ---------------------------------------------------------------------------

TEST(MeshValidation, TruncatedBinaryStl) {
  const std::string bytes = binary_stl_bytes(box());
  expect_rejected(bad_file("cut.stl", bytes.substr(0, 84 + 50 * 5 + 17)), "truncated binary STL");
  expect_rejected(bad_file("stub.stl", bytes.substr(0, 50)), "truncated binary STL (50 bytes)");
}

TEST(MeshValidation, BinaryStlFaceCountDisagreesWithSize) {
  expect_rejected(bad_file("more.stl", binary_stl_bytes(box(), "binary", 13)),
                  "header says 13 faces (734 bytes) but the file has 684 bytes");
  expect_rejected(bad_file("fewer.stl", binary_stl_bytes(box(), "binary", 11)),
                  "header says 11 faces (634 bytes) but the file has 684 bytes");
}

TEST(MeshValidation, BinaryStlHugeFaceCountWithoutData) {
  expect_rejected(bad_file("huge.stl", binary_stl_bytes({}, "binary", 0xFFFFFFFFll)),
                  "header says 4294967295 faces");
}

TEST(MeshValidation, AsciiStlWithGarbageLines) {
  std::string text = ascii_stl_text(box());
  const auto third_line = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;
  text.insert(third_line, "this line is garbage\n");
  expect_rejected(bad_file("garbage.stl", text), "ASCII STL syntax error on line 4");
}

TEST(MeshValidation, AsciiStlWithBadNumber) {
  std::string text = ascii_stl_text(box());
  text.replace(text.find("vertex 10 0 0"), 13, "vertex 10 0 zero");
  expect_rejected(bad_file("word.stl", text), "'zero' is not a number");
}

TEST(MeshValidation, AsciiStlWithoutEnd) {
  std::string text = ascii_stl_text(box());
  text.resize(text.size() / 2);
  text.resize(text.rfind('\n') + 1);
  expect_rejected(bad_file("half.stl", text), "truncated ASCII STL");
}

TEST(MeshValidation, OffAndPlyWithHugeCountsAndNoData) {
  expect_rejected(bad_file("huge.off", "OFF\n4000000000 4000000000 0\n"), "the OFF header declares 4000000000 vertices");
  expect_rejected(bad_file("huge.ply",
                           "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 4000000000\n"
                           "property list uchar int vertex_indices\nend_header\n"),
                  "the PLY header declares more elements than the file holds");
}

// --- Accepted inputs -----------------------------------------------------------------------

TEST(MeshValidation, InsideOutBoxIsReoriented) {
  const fs::path p = bad_file("inside-out.obj", obj_text(reversed(box())));
  const LoadedMesh m = read_solid(p);
  EXPECT_TRUE(m.report.reoriented);
  EXPECT_NEAR(m.report.volume_mm3, 500.0, 1e-9);
  const std::string err = expect_accepted(p);
  EXPECT_NE(err.find("reoriented"), std::string::npos) << err;
}

TEST(MeshValidation, QuadsAndPentagonsAreTriangulated) {
  // A house-shaped prism along y: pentagon ends, quad walls and roof, no triangle in the file.
  const Soup s{{{0, 0, 0}, {10, 0, 0}, {10, 0, 6}, {5, 0, 9}, {0, 0, 6},
                {0, 8, 0}, {10, 8, 0}, {10, 8, 6}, {5, 8, 9}, {0, 8, 6}},
               {{0, 1, 2, 3, 4}, {5, 9, 8, 7, 6},                                          // ends
                {0, 5, 6, 1}, {1, 6, 7, 2}, {2, 7, 8, 3}, {3, 8, 9, 4}, {4, 9, 5, 0}}};  // walls, roof, floor
  const fs::path p = bad_file("house.obj", obj_text(s));
  const LoadedMesh m = read_solid(p);
  EXPECT_EQ(m.report.triangulated_polygons, 7u);
  EXPECT_EQ(m.mesh.F.rows(), 2 * 3 + 5 * 2);
  EXPECT_NEAR(m.report.volume_mm3, (60 + 15) * 8.0, 1e-9);
  EXPECT_FALSE(m.report.reoriented);
  const std::string err = expect_accepted(p);
  EXPECT_NE(err.find("triangulated 7 polygons"), std::string::npos) << err;
}

TEST(MeshValidation, QuadBoxIsTriangulated) {
  const fs::path p = bad_file("quads.obj", obj_text(quad_box()));
  const LoadedMesh m = read_solid(p);
  EXPECT_EQ(m.report.triangulated_polygons, 6u);
  EXPECT_EQ(m.mesh.F.rows(), 12);
  EXPECT_NE(expect_accepted(p).find("triangulated"), std::string::npos);
}

TEST(MeshValidation, AsciiAndBinaryStlOfTheSameBoxAgree) {
  const fs::path ascii = bad_file("ascii.stl", ascii_stl_text(box()));
  const fs::path binary = bad_file("binary.stl", binary_stl_bytes(box()));
  const fs::path solid_header = bad_file("solid.stl", binary_stl_bytes(box(), "solid (a binary STL all the same)"));
  const fs::path blank_first = bad_file("blank.stl", std::string("\n").append(ascii_stl_text(box())));
  std::string crlf;
  for (char c : ascii_stl_text(box())) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const fs::path windows = bad_file("crlf.stl", crlf);
  const LoadedMesh a = read_solid(ascii);
  for (const auto& p : {binary, solid_header, blank_first, windows}) {
    SCOPED_TRACE(p.string());
    const LoadedMesh b = read_solid(p);
    EXPECT_EQ(a.mesh.F.rows(), 12);
    EXPECT_EQ(b.mesh.F.rows(), a.mesh.F.rows());
    EXPECT_EQ(b.mesh.V.rows(), a.mesh.V.rows());
    EXPECT_NEAR(b.report.volume_mm3, a.report.volume_mm3, 1e-9);
  }
  EXPECT_NEAR(a.report.volume_mm3, 500.0, 1e-9);
  for (const auto& p : {ascii, binary, solid_header}) expect_accepted(p);
}

TEST(MeshValidation, PlyAndOffBoxesRead) {
  const fs::path ply = bad_file("box.ply", ply_text(box()));
  const fs::path off = bad_file("box.off", off_text(box()));
  for (const auto& p : {ply, off}) {
    SCOPED_TRACE(p.string());
    const LoadedMesh m = read_solid(p);
    EXPECT_EQ(m.mesh.F.rows(), 12);
    EXPECT_NEAR(m.report.volume_mm3, 500.0, 1e-9);
    expect_accepted(p);
  }
}
