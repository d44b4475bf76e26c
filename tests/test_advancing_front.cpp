// The fill stage's advancing-front triangulation (Section 2.2, Fig. 9) and its Delaunay flips:
// validity (orientation, area, manifold edges), the Delaunay property, and the angle quality.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "advancing_front.h"
#include "planar_mesh.h"

using namespace isolayer::fill;

namespace {

constexpr double kPi = std::numbers::pi;

Points2 loop_of(const std::vector<Eigen::Vector2d>& pts) {
  Points2 l(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) l.row(static_cast<Eigen::Index>(i)) = pts[i];
  return l;
}

Points2 circle(double cx, double cy, double r, int n) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(cx + r * std::cos(2 * kPi * i / n), cy + r * std::sin(2 * kPi * i / n));
  return loop_of(p);
}

Points2 reversed(const Points2& l) { return l.colwise().reverse(); }

// Splits every edge into equal pieces no longer than `spacing`.
Points2 resample(const Points2& l, double spacing) {
  std::vector<Eigen::Vector2d> p;
  for (Eigen::Index i = 0, n = l.rows(); i < n; ++i) {
    const Eigen::Vector2d a = l.row(i).transpose(), b = l.row((i + 1) % n).transpose();
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing - 1e-9)));
    for (int k = 0; k < pieces; ++k) p.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  return loop_of(p);
}

Points2 polyline(std::initializer_list<std::pair<double, double>> xy, double spacing) {
  std::vector<Eigen::Vector2d> p;
  for (const auto& [x, y] : xy) p.emplace_back(x, y);
  return resample(loop_of(p), spacing);
}

Points2 square(double x0, double y0, double x1, double y1, double spacing) {
  return polyline({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, spacing);
}

double signed_area(const Points2& l) {
  double a = 0;
  for (Eigen::Index i = 0, n = l.rows(); i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    a += l(i, 0) * l(j, 1) - l(j, 0) * l(i, 1);
  }
  return a / 2;
}

double polygon_area(const PolygonWithHoles& poly) {
  double a = 0;
  for (const auto& l : poly.loops) a += signed_area(l);  // holes are clockwise: negative
  return a;
}

Eigen::Vector2d vertex(const PlanarMesh& m, int v) { return m.vertices.row(v).transpose(); }

double corner_angle(const Eigen::Vector2d& w, const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  const Eigen::Vector2d a = u - w, b = v - w;
  return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
}

double triangle_min_angle(const PlanarMesh& m, Eigen::Index t) {
  const auto p = vertex(m, m.triangles(t, 0)), q = vertex(m, m.triangles(t, 1)), r = vertex(m, m.triangles(t, 2));
  return std::min({corner_angle(p, q, r), corner_angle(q, r, p), corner_angle(r, p, q)});
}

double fraction_at_least_20deg(const PlanarMesh& m) {
  int good = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) good += triangle_min_angle(m, t) >= 20 * kPi / 180 - 1e-12;
  return m.triangles.rows() ? static_cast<double>(good) / static_cast<double>(m.triangles.rows()) : 0.0;
}

using DirectedEdges = std::map<std::pair<int, int>, int>;  // (u, v) → how many triangles have u→v

DirectedEdges directed_edges(const PlanarMesh& m) {
  DirectedEdges e;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) ++e[{m.triangles(t, k), m.triangles(t, (k + 1) % 3)}];
  return e;
}

// The output conventions of planar_mesh.h: the polygon's vertices first, loop after loop,
// with their sources; added vertices interior.
void expect_conventions(const PolygonWithHoles& poly, const PlanarMesh& m) {
  ASSERT_EQ(m.boundary_source.size(), static_cast<std::size_t>(m.vertices.rows()));
  int v = 0;
  for (std::size_t l = 0; l < poly.loops.size(); ++l)
    for (Eigen::Index i = 0; i < poly.loops[l].rows(); ++i, ++v) {
      ASSERT_EQ(m.vertices.row(v), poly.loops[l].row(i));
      EXPECT_EQ(m.boundary_source[v].loop, static_cast<int>(l));
      EXPECT_EQ(m.boundary_source[v].edge, i);
      EXPECT_EQ(m.boundary_source[v].t, 0.0);
    }
  for (; v < m.vertices.rows(); ++v) EXPECT_EQ(m.boundary_source[v].loop, -1) << "vertex " << v;
  // No position twice: the two sides of a hole's bridge share their vertices.
  std::set<std::pair<double, double>> seen;
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    EXPECT_TRUE(seen.insert({m.vertices(i, 0), m.vertices(i, 1)}).second) << "vertex " << i << " repeats a position";
}

// (1) counter-clockwise, non-degenerate triangles; (2) their areas add up to the polygon's;
// (3) each polygon edge is in exactly one triangle, with the region on its left, and every
// other edge in exactly two, once each way: a manifold triangulation of the region. Every
// vertex is used.
void expect_valid_triangulation(const PolygonWithHoles& poly, const PlanarMesh& m) {
  double area = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const auto p = vertex(m, m.triangles(t, 0)), q = vertex(m, m.triangles(t, 1)), r = vertex(m, m.triangles(t, 2));
    const double a = 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
    EXPECT_GT(a, 1e-12) << "triangle " << t;
    area += a;
  }
  const double expected = polygon_area(poly);
  EXPECT_NEAR(area, expected, 1e-9 * expected);

  DirectedEdges e = directed_edges(m);
  int offset = 0;
  for (const auto& l : poly.loops) {
    const int n = static_cast<int>(l.rows());
    for (int i = 0; i < n; ++i) {
      const int u = offset + i, w = offset + (i + 1) % n;
      EXPECT_EQ(e[std::make_pair(u, w)], 1) << "polygon edge " << u << "-" << w;
      EXPECT_EQ(e[std::make_pair(w, u)], 0) << "polygon edge " << u << "-" << w << " has a triangle outside";
      e.erase({u, w});
      e.erase({w, u});
    }
    offset += n;
  }
  for (const auto& [uv, count] : e) {
    ASSERT_EQ(count, 1) << "edge " << uv.first << "→" << uv.second << " in " << count << " triangles";
    const auto back = e.find({uv.second, uv.first});
    ASSERT_TRUE(back != e.end() && back->second == 1)
        << "edge " << uv.first << "-" << uv.second << " is on one triangle only but not on the polygon";
  }
  std::vector<char> used(static_cast<std::size_t>(m.vertices.rows()), 0);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(m.triangles(t, k))] = 1;
  for (std::size_t v = 0; v < used.size(); ++v) EXPECT_TRUE(used[v]) << "vertex " << v << " is in no triangle";
}

// (4) every interior edge is locally Delaunay: the angles opposite it sum to at most π.
void expect_delaunay(const PlanarMesh& m) {
  std::map<std::pair<int, int>, int> apex;  // u→v → the third vertex of its triangle
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) apex[{m.triangles(t, k), m.triangles(t, (k + 1) % 3)}] = m.triangles(t, (k + 2) % 3);
  int bad = 0;
  for (const auto& [uv, w] : apex) {
    const auto it = apex.find({uv.second, uv.first});
    if (it == apex.end() || uv.first > uv.second) continue;
    const auto u = vertex(m, uv.first), v = vertex(m, uv.second);
    const double sum = corner_angle(vertex(m, w), u, v) + corner_angle(vertex(m, it->second), u, v);
    if (sum > kPi + 1e-9) ++bad;
  }
  EXPECT_EQ(bad, 0) << "edges not locally Delaunay";
}

struct CaseResult {
  PlanarMesh mesh;
  double fraction20 = 0;
};

// Triangulates without and with flips, checks both, and prints the quality figures.
CaseResult run_case(const std::string& name, const PolygonWithHoles& poly, double target) {
  AdvancingFrontOptions o;
  o.target_edge = target;
  o.delaunay_flips = false;
  const PlanarMesh raw = advancing_front(poly, o);
  {
    SCOPED_TRACE(name + " (before flips)");
    expect_conventions(poly, raw);
    expect_valid_triangulation(poly, raw);
  }
  o.delaunay_flips = true;
  CaseResult r{advancing_front(poly, o)};
  SCOPED_TRACE(name);
  expect_conventions(poly, r.mesh);
  expect_valid_triangulation(poly, r.mesh);
  expect_delaunay(r.mesh);
  r.fraction20 = fraction_at_least_20deg(r.mesh);
  double min_angle = kPi;
  for (Eigen::Index t = 0; t < r.mesh.triangles.rows(); ++t) min_angle = std::min(min_angle, triangle_min_angle(r.mesh, t));
  std::cout << std::fixed << std::setprecision(1) << "[advancing_front] " << name << ": "
            << r.mesh.vertices.rows() << " vertices, " << r.mesh.triangles.rows() << " triangles, "
            << 100 * r.fraction20 << "% with min angle >= 20 deg (before flips "
            << 100 * fraction_at_least_20deg(raw) << "%), smallest angle " << min_angle * 180 / kPi << " deg\n";
  return r;
}

PolygonWithHoles single(Points2 outer) { return PolygonWithHoles{{std::move(outer)}}; }

Points2 star(int spikes, double r_out, double r_in, double spacing) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 2 * spikes; ++i) {
    const double r = i % 2 ? r_in : r_out, a = kPi * i / spikes;
    p.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return resample(loop_of(p), spacing);
}

// A smooth non-convex blob, r = 10 (1 + 0.25 cos 3θ), with boundary points `spacing` apart.
Points2 blob(double spacing) {
  std::vector<Eigen::Vector2d> p;
  const int fine = 4000;
  for (int i = 0; i < fine; ++i) {
    const double a = 2 * kPi * i / fine, r = 10 * (1 + 0.25 * std::cos(3 * a));
    p.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  // Walk the fine curve, keeping a point each time the chord reaches the spacing.
  std::vector<Eigen::Vector2d> out{p[0]};
  for (int i = 1; i < fine; ++i)
    if ((p[i] - out.back()).norm() >= spacing && (p[0] - p[i]).norm() >= 0.5 * spacing) out.push_back(p[i]);
  return loop_of(out);
}

}  // namespace

TEST(AdvancingFront, Square) {
  const auto r = run_case("square 10x10, edges 1, target 1", single(square(0, 0, 10, 10, 1)), 1);
  EXPECT_GE(r.fraction20, 0.9);
}

TEST(AdvancingFront, Disk) {
  const double spacing = 2 * 10 * std::sin(kPi / 100);
  const auto disk = single(circle(0, 0, 10, 100));
  const auto r = run_case("disk r 10, 100 points, target = spacing", disk, spacing);
  EXPECT_GE(r.fraction20, 0.9);
}

TEST(AdvancingFront, LShape) {
  run_case("L-shape, edges 1, target 1", single(polyline({{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}}, 1)), 1);
}

TEST(AdvancingFront, Star) {
  run_case("star, 10 spikes, edges 0.5, target 0.5", single(star(10, 10, 5, 0.5)), 0.5);
}

TEST(AdvancingFront, LongThinRectangle) {
  run_case("rectangle 40x1, edges 0.5, target 0.5", single(square(0, 0, 40, 1, 0.5)), 0.5);
  run_case("rectangle 40x1, edges 1, target 1", single(square(0, 0, 40, 1, 1)), 1);
}

TEST(AdvancingFront, SquareWithSquareHole) {
  PolygonWithHoles poly{{square(0, 0, 20, 20, 1), reversed(square(6, 6, 14, 14, 1))}};
  const auto r = run_case("square 20x20 with an 8x8 hole, edges 1, target 1", poly, 1);
  EXPECT_GE(r.fraction20, 0.9);
}

TEST(AdvancingFront, DiskWithTwoRoundHoles) {
  const double spacing = 2 * 10 * std::sin(kPi / 100);
  PolygonWithHoles poly{{circle(0, 0, 10, 100), reversed(circle(-5, 0, 2.5, 25)), reversed(circle(5, 0.5, 2.5, 25))}};
  const auto r = run_case("disk with two round holes, target = spacing", poly, spacing);
  EXPECT_GE(r.fraction20, 0.9);
}

TEST(AdvancingFront, CShapeWithNarrowGap) {
  // A slot 0.2 wide, a fifth of the target, cuts the square nearly in two.
  const Points2 c = polyline({{0, 0}, {10, 0}, {10, 4.9}, {3, 4.9}, {3, 5.1}, {10, 5.1}, {10, 10}, {0, 10}}, 1);
  run_case("C-shape with a 0.2 gap, edges 1, target 1", single(c), 1);
}

TEST(AdvancingFront, BoundaryAtTargetAndCoarser) {
  const auto r = run_case("blob, edges = target = 1", single(blob(1)), 1);
  EXPECT_GE(r.fraction20, 0.9);
  const auto coarse = run_case("blob, edges 3x target (1 vs 1/3)", single(blob(1)), 1.0 / 3);
  EXPECT_GT(coarse.mesh.vertices.rows(), 4 * r.mesh.vertices.rows());  // refined towards the target
}

TEST(AdvancingFront, SquareWithAGridOfHoles) {
  // Nine holes whose rightmost sides line up in threes (bridges may end on other holes), the
  // last one 0.1 from the outer boundary, a tenth of the target.
  PolygonWithHoles poly{{square(0, 0, 30, 30, 1)}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double x = 3 + 9 * i, y = 3 + 9 * j, w = i == 2 && j == 2 ? 8.9 : 5;
      poly.loops.push_back(reversed(square(x, y, x + w, y + w, 1)));
    }
  run_case("square 30x30 with 9 square holes, one 0.1 from the side, target 1", poly, 1);
}

TEST(AdvancingFront, RandomPolygonsAreTriangulated) {
  // Star-shaped polygons with random radii (non-convex, with sharp reflex and convex corners)
  // and random round holes, at random targets relative to their boundary spacing.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 5 + static_cast<int>(u(rng) * 40);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(2 * kPi * u(rng));
    std::sort(angles.begin(), angles.end());
    std::vector<Eigen::Vector2d> p;
    for (double a : angles) {
      const double r = 10 * (0.5 + 0.5 * u(rng));
      p.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    PolygonWithHoles poly{{resample(loop_of(p), 0.5 + 1.5 * u(rng))}};
    if (trial % 2) {  // holes inside the radius-5 disk, which every such polygon contains
      const int holes = 1 + trial % 3;
      for (int h = 0; h < holes; ++h) {
        const double a = 2 * kPi * h / holes + u(rng), r = 0.6 + 0.4 * u(rng);
        poly.loops.push_back(reversed(circle(3 * std::cos(a), 3 * std::sin(a), r, 6 + static_cast<int>(12 * u(rng)))));
      }
    }
    AdvancingFrontOptions o;
    o.target_edge = 0.3 + 1.5 * u(rng);
    SCOPED_TRACE("trial " + std::to_string(trial));
    PlanarMesh m;
    ASSERT_NO_THROW(m = advancing_front(poly, o));
    expect_conventions(poly, m);
    expect_valid_triangulation(poly, m);
    expect_delaunay(m);
  }
}

TEST(AdvancingFront, RejectsBadInput) {
  AdvancingFrontOptions o;
  EXPECT_THROW(advancing_front(single(reversed(square(0, 0, 1, 1, 1))), o), std::invalid_argument);
  EXPECT_THROW(advancing_front(PolygonWithHoles{{square(0, 0, 4, 4, 1), square(1, 1, 2, 2, 1)}}, o),
               std::invalid_argument);  // a counter-clockwise hole
  o.target_edge = 0;
  EXPECT_THROW(advancing_front(single(square(0, 0, 1, 1, 1)), o), std::invalid_argument);
}

TEST(MakeDelaunay, FlipsAnIllegalDiagonalButNeverAPolygonEdge) {
  // A flat rhombus split along its long diagonal: the flip makes it the short one.
  PlanarMesh m;
  m.vertices.resize(4, 2);
  m.vertices << 0, 0, 2, -0.5, 4, 0, 2, 0.5;
  m.triangles.resize(2, 3);
  m.triangles << 0, 1, 2, 0, 2, 3;
  m.boundary_source = {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 3, 0}};
  make_delaunay(m);
  const DirectedEdges e = directed_edges(m);
  EXPECT_TRUE(e.count({1, 3}) || e.count({3, 1}));
  expect_delaunay(m);
  // When 0-2 is a polygon edge (vertices 0, 1, 2 forming loop 0), it is never flipped.
  PlanarMesh fixed = m;
  fixed.triangles << 0, 1, 2, 0, 2, 3;
  fixed.boundary_source = {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {-1, 0, 0}};
  make_delaunay(fixed);
  const DirectedEdges f = directed_edges(fixed);
  EXPECT_TRUE(f.count({0, 2}) || f.count({2, 0}));
}
