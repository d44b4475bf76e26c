// The fill stage's flattening of a patch's loops (stages/fill/flatten.h; Section 2.2, Eq. 6):
// the simple-polygon check on known polygons, the projection along d_p where it is simple, and
// the maps to circles by arc length where it is not (a single loop: CircleMap; with holes:
// HoledDiskMap), checked against the circle each must give.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "flatten.h"
#include "pca.h"

using namespace isolayer;
using namespace isolayer::fill;

namespace {

constexpr double kPi = std::numbers::pi;

Points2 loop2(const std::vector<Eigen::Vector2d>& p) {
  Points2 l(static_cast<Eigen::Index>(p.size()), 2);
  for (std::size_t i = 0; i < p.size(); ++i) l.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return l;
}

Points2 square2(double x0, double y0, double x1, double y1) { return loop2({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }

double signed_area(const Points2& p) {
  double a = 0;
  for (Eigen::Index i = 0, n = p.rows(); i < n; ++i) a += p(i, 0) * p((i + 1) % n, 1) - p((i + 1) % n, 0) * p(i, 1);
  return a / 2;
}

// Cumulative chord length at each point of a closed loop, and the perimeter.
std::vector<double> arc_lengths(const Points3& loop, double& perimeter) {
  std::vector<double> s;
  perimeter = 0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) {
    s.push_back(perimeter);
    perimeter += (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
  }
  return s;
}

// A strip 60 x 20 mm folded into a U about a line along y (bend radius 2 mm at x = 25): the arm
// u > 31.3 lies 4 mm above the arm u < 25 and reaches back past it to x = -3.7, so seen along
// z (the strip's least variance) its outline overlaps itself. The fold is an isometry: a loop
// drawn on the flat strip keeps its lengths.
Eigen::Vector3d folded(double u, double v) {
  const double a = 25, r = 2;
  if (u <= a) return {u, v, 0};
  if (u <= a + kPi * r) return {a + r * std::sin((u - a) / r), v, r - r * std::cos((u - a) / r)};
  return {a - (u - a - kPi * r), v, 2 * r};
}

// The strip's outline, counter-clockwise in (u, v), points `spacing` apart.
Points3 folded_outline(double spacing) {
  std::vector<Eigen::Vector3d> p;
  const auto edge = [&](Eigen::Vector2d from, Eigen::Vector2d to) {
    const int n = static_cast<int>(std::round((to - from).norm() / spacing));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d uv = from + (to - from) * (static_cast<double>(k) / n);
      p.push_back(folded(uv.x(), uv.y()));
    }
  };
  edge({0, 0}, {60, 0});
  edge({60, 0}, {60, 20});
  edge({60, 20}, {0, 20});
  edge({0, 20}, {0, 0});
  Points3 out(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t i = 0; i < p.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return out;
}

// A round hole of radius r at (u, v) on the strip, clockwise in (u, v), n points.
Points3 folded_hole(double u, double v, double r, int n) {
  Points3 out(n, 3);
  for (int i = 0; i < n; ++i) out.row(i) = folded(u + r * std::cos(-2 * kPi * i / n), v + r * std::sin(-2 * kPi * i / n)).transpose();
  return out;
}

PrincipalFrame frame_seen_from_above(const Points3& outer) {
  PrincipalFrame frame = principal_frame(outer);
  if (frame.dp.z() < 0) frame.flip();
  return frame;
}

// Every point of `flat` lies on the circle about `centre` of radius `radius`, at the angle
// `phase0 ± 2π s_i / perimeter` of its loop's arc length s_i (+ counter-clockwise).
void expect_on_circle_by_arc_length(const Points2& flat, const Points3& loop, const Eigen::Vector2d& centre, double radius,
                                    bool clockwise) {
  ASSERT_EQ(flat.rows(), loop.rows());
  double perimeter = 0;
  const std::vector<double> s = arc_lengths(loop, perimeter);
  const auto angle = [&](Eigen::Index i) { return std::atan2(flat(i, 1) - centre.y(), flat(i, 0) - centre.x()); };
  const double phase0 = angle(0);
  for (Eigen::Index i = 0; i < flat.rows(); ++i) {
    EXPECT_NEAR((flat.row(i).transpose() - centre).norm(), radius, 1e-9 * radius) << i;
    const double expected = phase0 + (clockwise ? -1 : 1) * 2 * kPi * s[static_cast<std::size_t>(i)] / perimeter;
    EXPECT_NEAR(std::remainder(angle(i) - expected, 2 * kPi), 0, 1e-9) << i;
  }
}

}  // namespace

TEST(Flatten, SimplePolygonCheckOnKnownPolygons) {
  const Points2 outer = square2(0, 0, 10, 10);
  EXPECT_TRUE(is_valid_polygon({{outer}}));
  EXPECT_FALSE(is_valid_polygon({{Points2(outer.colwise().reverse())}})) << "clockwise outer loop";
  EXPECT_FALSE(is_valid_polygon({{loop2({{0, 0}, {10, 10}, {10, 0}, {0, 10}})}})) << "bow tie";
  EXPECT_FALSE(is_valid_polygon({{loop2({{0, 0}, {10, 0}})}})) << "two points";
  EXPECT_FALSE(is_valid_polygon({})) << "no loop";
  const Points2 hole = square2(3, 3, 6, 6).colwise().reverse();
  EXPECT_TRUE(is_valid_polygon({{outer, hole}}));
  EXPECT_FALSE(is_valid_polygon({{outer, Points2(hole.colwise().reverse())}})) << "counter-clockwise hole";
  EXPECT_FALSE(is_valid_polygon({{outer, Points2(square2(12, 3, 15, 6).colwise().reverse())}})) << "hole outside";
  EXPECT_FALSE(is_valid_polygon({{outer, Points2(square2(8, 3, 12, 6).colwise().reverse())}})) << "hole across the outer loop";
  EXPECT_FALSE(is_valid_polygon({{outer, hole, Points2(square2(4, 4, 5, 5).colwise().reverse())}})) << "hole in a hole";
  EXPECT_FALSE(is_valid_polygon({{outer, hole, Points2(square2(5, 5, 8, 8).colwise().reverse())}})) << "holes crossing";
  EXPECT_FALSE(is_valid_polygon({{outer, Points2(square2(0, 3, 6, 6).colwise().reverse())}})) << "hole touching the outer loop";
  EXPECT_TRUE(is_valid_polygon({{outer, hole, Points2(square2(7, 7, 9, 9).colwise().reverse())}}));
}

// A plane loop with a hole, tilted 30° about x: the projection is simple, so each point is its
// frame coordinates (Eq. 6), loops and points in their order.
TEST(Flatten, ASimpleProjectionIsThePointsInTheFrame) {
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  const auto tilted = [&](const Points2& flat) {
    Points3 p(flat.rows(), 3);
    for (Eigen::Index i = 0; i < flat.rows(); ++i) p.row(i) << flat(i, 0), c * flat(i, 1), s * flat(i, 1) + 7;
    return p;
  };
  const std::vector<Points3> loops = {tilted(square2(0, 0, 20, 10)), tilted(square2(4, 3, 8, 6).colwise().reverse())};
  PrincipalFrame frame = principal_frame(loops.front());
  if (frame.dp.dot(Eigen::Vector3d(0, -s, c)) < 0) frame.flip();
  const FlatPatch flat = flatten(loops, frame);
  EXPECT_EQ(flat.method, Flattening::Projection);
  EXPECT_EQ(flat.hole_scale, 1);
  ASSERT_EQ(flat.polygon.loops.size(), 2u);
  for (std::size_t l = 0; l < 2; ++l)
    for (Eigen::Index i = 0; i < loops[l].rows(); ++i)
      EXPECT_EQ(Eigen::Vector2d(flat.polygon.loops[l].row(i).transpose()), frame.project(loops[l].row(i).transpose())) << l << " " << i;
  EXPECT_NEAR(signed_area(flat.polygon.loops[0]), 200, 1e-9) << "the loop's own area: the plane is the frame's";
}

// The folded strip's outline does not project simply; it goes to the circle of its own
// perimeter (R = P / 2π about the origin), counter-clockwise, each point at the angle of its
// arc length, so each boundary edge of length h becomes a chord 2R sin(h / 2R), within
// h³ / 24R² of h.
TEST(Flatten, AFoldedLoopGoesToTheCircleOfItsPerimeterByArcLength) {
  const Points3 outline = folded_outline(1.0);
  const PrincipalFrame frame = frame_seen_from_above(outline);
  PolygonWithHoles projected;
  projected.loops.emplace_back(outline.rows(), 2);
  for (Eigen::Index i = 0; i < outline.rows(); ++i) projected.loops[0].row(i) = frame.project(outline.row(i).transpose()).transpose();
  ASSERT_FALSE(is_valid_polygon(projected)) << "the test needs a loop whose projection is not simple";

  const FlatPatch flat = flatten({outline}, frame);
  EXPECT_EQ(flat.method, Flattening::CircleMap);
  EXPECT_EQ(flat.hole_scale, 1);
  ASSERT_EQ(flat.polygon.loops.size(), 1u);
  EXPECT_TRUE(is_valid_polygon(flat.polygon));
  double perimeter = 0;
  (void)arc_lengths(outline, perimeter);
  EXPECT_NEAR(perimeter, 160, 0.2) << "the fold keeps the strip's lengths (the bend's chords a little short)";
  const double R = perimeter / (2 * kPi);
  const Points2& circle = flat.polygon.loops[0];
  expect_on_circle_by_arc_length(circle, outline, Eigen::Vector2d::Zero(), R, false);
  EXPECT_NEAR(std::atan2(circle(0, 1), circle(0, 0)), 0, 1e-12) << "the first point at angle 0";
  EXPECT_NEAR(signed_area(circle), kPi * R * R, kPi * R * R * 1e-3);
  for (Eigen::Index i = 0; i < outline.rows(); ++i) {
    const Eigen::Index j = (i + 1) % outline.rows();
    const double h = (outline.row(j) - outline.row(i)).norm(), chord = (circle.row(j) - circle.row(i)).norm();
    EXPECT_NEAR(chord, 2 * R * std::sin(h / (2 * R)), 1e-9) << i;
    EXPECT_LE(h - chord, h * h * h / (24 * R * R) + 1e-12) << i;
  }
}

// With a round hole on the lower arm the outline still does not project simply: the outer loop
// goes to the same circle as alone, and the hole to a circle of its own perimeter (hole_scale
// 1: it fits), clockwise by arc length, inside the disk with at least the loops' mean point spacing to spare.
TEST(Flatten, AHoleOfAFoldedLoopGoesToACircleOfItsPerimeterInsideTheDisk) {
  const Points3 outline = folded_outline(1.0), hole = folded_hole(12, 10, 3, 19);
  const PrincipalFrame frame = frame_seen_from_above(outline);
  const FlatPatch flat = flatten({outline, hole}, frame);
  EXPECT_EQ(flat.method, Flattening::HoledDiskMap);
  EXPECT_EQ(flat.hole_scale, 1);
  ASSERT_EQ(flat.polygon.loops.size(), 2u);
  EXPECT_TRUE(is_valid_polygon(flat.polygon));
  double perimeter = 0, hole_perimeter = 0;
  (void)arc_lengths(outline, perimeter);
  (void)arc_lengths(hole, hole_perimeter);
  const double R = perimeter / (2 * kPi), r = hole_perimeter / (2 * kPi);
  EXPECT_EQ(flat.polygon.loops[0], flatten({outline}, frame).polygon.loops[0]);
  // Evenly spaced points of a circle: their mean is its centre.
  const Eigen::Vector2d centre = flat.polygon.loops[1].colwise().mean().transpose();
  expect_on_circle_by_arc_length(flat.polygon.loops[1], hole, centre, r, true);
  EXPECT_LT(signed_area(flat.polygon.loops[1]), 0);
  const double spacing = (perimeter + hole_perimeter) / static_cast<double>(outline.rows() + hole.rows());
  EXPECT_LE(centre.norm() + r, R - spacing + 1e-9) << "a mean point spacing inside the outer circle";
}
