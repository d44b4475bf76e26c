// The fill stage's closed spline and its resampling (stages/fill/spline.h; Section 2.2, Fig. 8):
// against a circle, whose length, chords and sagittas are known.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "spline.h"

using namespace isolayer;
using namespace isolayer::fill;

namespace {

constexpr double kPi = std::numbers::pi;

// n points evenly spaced on the circle of radius r about (cx, cy) at height z, counter-clockwise.
Points3 circle(double r, int n, double cx = 0, double cy = 0, double z = 0) {
  Points3 p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << cx + r * std::cos(2 * kPi * i / n), cy + r * std::sin(2 * kPi * i / n), z;
  return p;
}

double radius_at(const ClosedSpline& s, double arc, double cx = 0, double cy = 0) {
  const Eigen::Vector3d q = s.at(arc);
  return std::hypot(q.x() - cx, q.y() - cy);
}

}  // namespace

// Through 64 points of a circle of radius 10 the centripetal Catmull-Rom spline stays within
// 1e-4 mm of the circle (its error is O(h^4 / r^3) for chords h = 0.98 mm), so its length is
// 2π r to that order, and it passes through every given point.
TEST(ClosedSpline, ThroughPointsOfACircleIsTheCircle) {
  const double r = 10;
  const ClosedSpline s(circle(r, 64, 3, -2, 5));
  EXPECT_NEAR(s.length(), 2 * kPi * r, 1e-3);
  EXPECT_GT(s.length(), 64 * 2 * r * std::sin(kPi / 64)) << "longer than the polygon through its points";
  for (int k = 0; k <= 1000; ++k) {
    const double arc = s.length() * k / 1000;
    EXPECT_NEAR(radius_at(s, arc, 3, -2), r, 1e-4) << arc;
    EXPECT_NEAR(s.at(arc).z(), 5, 1e-12);
  }
  // The first point is at arc 0; each later one at its angle's share of the length.
  for (int i = 0; i < 64; ++i) {
    const Eigen::Vector3d q = s.at(s.length() * i / 64);
    EXPECT_NEAR(std::remainder(std::atan2(q.y() + 2, q.x() - 3) - 2 * kPi * i / 64, 2 * kPi), 0, 2e-4) << i;
  }
}

// `at` is parametrised by arc length: equal steps of s give equal chords, to the accuracy of
// the arc-length table (16 samples per segment, u linear between them: 2.3 % on this 7-point
// loop, whose parametric speed varies most), and s is taken modulo the length.
TEST(ClosedSpline, ArcLengthParameterIsPeriodicAndUniform) {
  const ClosedSpline s(circle(5, 7));  // few points: the spline is far from uniform in its knots
  const double L = s.length(), step = L / 200;
  double lo = 1e9, hi = 0;
  for (int k = 0; k < 200; ++k) {
    const double chord = (s.at((k + 1) * step) - s.at(k * step)).norm();
    lo = std::min(lo, chord), hi = std::max(hi, chord);
  }
  EXPECT_LT((hi - lo) / step, 0.03) << "chords " << lo << " to " << hi << " for steps of " << step;
  for (const double arc : {0.0, 0.3 * L, 0.77 * L}) {
    EXPECT_LT((s.at(arc + L) - s.at(arc)).norm(), 1e-9);
    EXPECT_LT((s.at(arc - 3 * L) - s.at(arc)).norm(), 1e-9);
  }
  EXPECT_LT((s.at(-0.25 * L) - s.at(0.75 * L)).norm(), 1e-9);
}

// Resampling a circle of radius 10 (length 62.8 mm): with a target edge of 2 mm and no tight
// chordal bound, n = ceil(L / 2) = 32 points γ = L/n apart; the chordal error is then the
// sagitta r (1 - cos(π/n)) of the circle. A bound of 0.01 mm asks for chords under
// sqrt(8 r ε0) = 0.89 mm, at least 71 points, and is met.
TEST(ClosedSpline, ResamplingKeepsTheSpacingAndTheChordalBound) {
  const double r = 10;
  const ClosedSpline s(circle(r, 90));
  const ResampledLoop coarse = resample(s, 2.0, 1.0);
  const int n = static_cast<int>(std::ceil(s.length() / 2.0));
  ASSERT_EQ(coarse.points.rows(), n);
  EXPECT_NEAR(coarse.spacing, s.length() / n, 1e-12);
  EXPECT_LE(coarse.spacing, 2.0);
  EXPECT_NEAR(coarse.chordal_error, r * (1 - std::cos(kPi / n)), 1e-4);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(coarse.arc[static_cast<std::size_t>(i)], s.length() * i / n, 1e-12);
    EXPECT_NEAR(coarse.points.row(i).head<2>().norm(), r, 1e-4);
    EXPECT_NEAR((coarse.points.row((i + 1) % n) - coarse.points.row(i)).norm(), 2 * r * std::sin(kPi / n), 1e-4);
  }

  const ResampledLoop fine = resample(s, 2.0, 0.01);
  EXPECT_LE(fine.chordal_error, 0.01);
  EXPECT_GE(fine.points.rows(), static_cast<Eigen::Index>(std::ceil(2 * kPi * r / std::sqrt(8 * r * 0.01))));
  EXPECT_NEAR(fine.chordal_error, r * (1 - std::cos(kPi / static_cast<double>(fine.points.rows()))), 1e-4);
}

// A loop shorter than the target edge still gets min_points points.
TEST(ClosedSpline, ShortLoopsGetTheMinimumNumberOfPoints) {
  const ClosedSpline s(circle(0.1, 8));
  EXPECT_EQ(resample(s, 2.0, 1.0).points.rows(), 6);
  EXPECT_EQ(resample(s, 2.0, 1.0, 9).points.rows(), 9);
}
