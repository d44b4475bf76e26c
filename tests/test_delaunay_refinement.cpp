// fill's constrained Delaunay refinement (delaunay_refinement.h): the angle and edge bounds
// it promises on a thin rectangle and a square with a hole, and the loud failure on a sliver
// that would need millions of points (the planar baseline's top level of
// tests/data/remesh/fin.off once did: 3 GB and killed).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "delaunay_refinement.h"

using namespace isolayer::fill;

namespace {

Points2 rectangle(double x0, double y0, double x1, double y1, bool clockwise = false) {
  Points2 p(4, 2);
  p << x0, y0, x1, y0, x1, y1, x0, y1;
  if (clockwise) p = p.colwise().reverse().eval();
  return p;
}

double smallest_angle(const PlanarMesh& m, Eigen::Index t) {
  double smallest = std::numbers::pi;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d a = m.vertices.row(m.triangles(t, k)), b = m.vertices.row(m.triangles(t, (k + 1) % 3)),
                          c = m.vertices.row(m.triangles(t, (k + 2) % 3));
    const Eigen::Vector2d u = b - a, v = c - a;
    smallest = std::min(smallest, std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)));
  }
  return smallest;
}

double area(const PlanarMesh& m) {
  double s = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector2d a = m.vertices.row(m.triangles(t, 0)), b = m.vertices.row(m.triangles(t, 1)),
                          c = m.vertices.row(m.triangles(t, 2));
    s += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  }
  return s;
}

}  // namespace

TEST(DelaunayRefinement, ThinRectangleKeepsTheAngleAndEdgeBounds) {
  PolygonWithHoles poly{{rectangle(-12, -0.4, 12, 0.4)}};
  DelaunayRefinementOptions o;
  const PlanarMesh m = delaunay_refinement(poly, o);
  EXPECT_NEAR(area(m), 24 * 0.8, 1e-9);  // every triangle counter-clockwise, the rectangle filled once
  const double bound = std::asin(std::sqrt(o.shape_bound));  // B = sin² α
  double angle = std::numbers::pi, edge = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    angle = std::min(angle, smallest_angle(m, t));
    for (int k = 0; k < 3; ++k)
      edge = std::max(edge, (m.vertices.row(m.triangles(t, k)) - m.vertices.row(m.triangles(t, (k + 1) % 3))).norm());
  }
  EXPECT_GE(angle, bound - 1e-9);
  EXPECT_LE(edge, o.target_edge + 1e-9);
}

TEST(DelaunayRefinement, HoleIsLeftEmpty) {
  PolygonWithHoles poly{{rectangle(0, 0, 10, 10), rectangle(4, 4, 6, 6, true)}};
  const PlanarMesh m = delaunay_refinement(poly, {});
  EXPECT_NEAR(area(m), 100 - 4, 1e-9);
}

TEST(DelaunayRefinement, SliverFailsLoudlyInsteadOfExhaustingMemory) {
  // 24 mm long, 10 nm wide: the 20.7° bound needs edges ~10 nm, some 2.4 million points.
  PolygonWithHoles poly{{rectangle(-12, 0, 12, 1e-5)}};
  try {
    delaunay_refinement(poly, {});
    FAIL() << "a 10 nm sliver was refined";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sliver"), std::string::npos) << e.what();
  }
}
