// Head clearance in the path stage (issue 15, "Avoiding"): the nozzle cone against printed
// surfaces and the plate with analytic answers, and the axes plan_patch chooses beside a printed
// column: the paper's axis where the head is clear, the nearest clear axis in the HT cone where
// it is not, unresolved where none is.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "clear_axes.h"
#include "cli.h"
#include "error.h"
#include "head_clearance.h"
#include "machine.h"
#include "printhead.h"
#include "mesh_geometry.h"
#include "obstacles.h"
#include "path.h"
#include "shapes.h"
#include "surface_trees.h"

using namespace isolayer;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kDeg = M_PI / 180;

TriangleMesh translated(TriangleMesh m, const Vec3& by) {
  m.V.rowwise() += by.transpose();
  return m;
}

// The axis tilted by `tilt` from +Z towards +X.
Vec3 leaning(double tilt) { return {std::sin(tilt), 0, std::cos(tilt)}; }

// The nozzle cone alone (tip radius 0.5, 30°, 10 mm), eroded by the tolerance 0.25: its top
// cap at kTop = 9.75 mm up the axis, of radius 0.5 + 9.75 tan 30° - 0.25 / cos 30° (the side
// moves in by 0.25 along its normal).
machine::Printhead cone_only() {
  machine::Printhead h;
  h.block.reset();
  h.carriage.reset();
  return h;
}
const machine::HeadChecker kCone(cone_only(), machine::HeadCheckOptions{});
const machine::BuildPlate kPlate;
const double kTop = 9.75;
const double kTopRadius = 0.5 + kTop * std::tan(30 * kDeg) - 0.25 / std::cos(30 * kDeg);

// A printed column: disks of radius 3 stacked every 0.5 mm from z = 0 to 30 (layer surfaces,
// as slice.h5 holds them), its axis at x = 3 + face so that its face nearest the origin is at
// x = face.
struct Column {
  std::vector<part::TriangleHierarchy> layers;
  explicit Column(double face) {
    for (int k = 0; k <= 60; ++k) layers.emplace_back(translated(test::disk(3, 12), Vec3(3 + face, 0, 0.5 * k)), 0);
  }
  std::vector<const part::TriangleHierarchy*> surfaces() const {
    std::vector<const part::TriangleHierarchy*> out;
    for (const auto& l : layers) out.push_back(&l);
    return out;
  }
};

}  // namespace

// The eroded cone's lowest point is on its tip rim or its top rim: with the tip h above a
// printed plane (or the plate) and the axis tilted by t, the top rim dips to
// h + kTop cos t - kTopRadius sin t. For h = 0.5 that crosses the plane at t = 61.6°; the tip
// rim never comes within the resolution (0.1 mm) of it. Near the crossing the rim moves 0.2 mm
// a degree.
TEST(Clearance, TiltedConeMeetsAPlaneAndThePlateWhereItsRimDipsUnderThem) {
  const double h = 0.5;
  const double crossing = [&] {  // solve h + L cos t = R(L) sin t
    const double r = std::hypot(kTop, kTopRadius), phi = std::atan2(kTop, kTopRadius);
    return std::asin(h / r) + phi;
  }();
  ASSERT_NEAR(crossing / kDeg, 61.6, 0.1);
  const part::TriangleHierarchy plane(translated(test::disk(40, 40), Vec3(0, 0, 5)), 0);
  const path::HeadClearance on_plane({&plane}, kCone, kPlate), on_plate({}, kCone, kPlate);
  for (const double t : {0.0, 30.0, 55.0, crossing / kDeg - 1.5, crossing / kDeg + 1.5, 70.0, 85.0}) {
    const Vec3 a(std::sin(t * kDeg), 0, std::cos(t * kDeg));
    const bool clear = t * kDeg < crossing;
    EXPECT_EQ(on_plane.check(Vec3(0, 0, 5 + h), a), clear ? path::HeadHit::none : path::HeadHit::material) << t;
    EXPECT_EQ(on_plate.check(Vec3(0, 0, h), a), clear ? path::HeadHit::none : path::HeadHit::plate) << t;
  }
  // A tip 0.4 mm under the plane's surface: the cone's bottom (eroded: 0.25 mm up) is in the
  // material; 0.2 mm under it is a contact within the tolerance.
  EXPECT_EQ(on_plane.check(Vec3(0, 0, 4.6), Vec3::UnitZ()), path::HeadHit::material);
  EXPECT_EQ(on_plane.check(Vec3(0, 0, 4.8), Vec3::UnitZ()), path::HeadHit::none);
  // Nothing printed: the plane's hierarchy far below the head is not reached.
  EXPECT_EQ(on_plane.check(Vec3(0, 0, 30), leaning(40 * kDeg)), path::HeadHit::none);
}

// Beside the column whose face is 8 mm away, the eroded cone tilted by β towards it reaches
// kTop sin β + kTopRadius cos β towards it: 5.84 mm upright (clear), 9.93 mm at 30° (a hit); the
// largest clear tilt towards it is where that reach is 8 mm: β = 13.8°.
TEST(Clearance, ConeLeaningTowardsAColumnHitsItUprightIsClear) {
  const Column column(8.0);
  const path::HeadClearance c(column.surfaces(), kCone, kPlate);
  const Vec3 tip(0, 0, 10);
  const double r = std::hypot(kTop, kTopRadius), phi = std::atan2(kTopRadius, kTop);
  const double largest = std::asin(8.0 / r) - phi;
  ASSERT_NEAR(largest / kDeg, 13.8, 0.1);
  EXPECT_EQ(c.check(tip, Vec3::UnitZ()), path::HeadHit::none);
  EXPECT_EQ(c.check(tip, leaning(30 * kDeg)), path::HeadHit::material);
  EXPECT_EQ(c.check(tip, leaning(largest - 1.5 * kDeg)), path::HeadHit::none);
  // 0.5 mm layers leave the column's side between them: a rim 0.5 mm into it is seen.
  EXPECT_EQ(c.check(tip, leaning(largest + 3 * kDeg)), path::HeadHit::material);
  // Leaning away, or sideways, is clear.
  EXPECT_EQ(c.check(tip, leaning(-40 * kDeg)), path::HeadHit::none);
  EXPECT_EQ(c.check(tip, Vec3(0, std::sin(40 * kDeg), std::cos(40 * kDeg))), path::HeadHit::none);
}

// The chooser's answer for a support direction leaning 30° towards the column: the clear axis
// nearest to it is in the plane of the lean at the largest clear tilt, 16.2° from it (within
// the candidate pattern's spacing), inside the HT cone (48.2°) about q' -> q.
TEST(Clearance, NearestClearAxisInTheHtConeLeansBackFromTheColumn) {
  const Column column(8.0);
  const path::HeadClearance c(column.surfaces(), kCone, kPlate);
  const path::AxisCone cone;
  const Vec3 tip(0, 0, 10), support = leaning(30 * kDeg);
  const auto pattern = path::cap_directions(cone.max_off_support, 3000);  // about 1.5° apart
  const std::optional<Vec3> a = path::nearest_clear_axis(tip, support, support, pattern, cone, c);
  ASSERT_TRUE(a);
  EXPECT_EQ(c.check(tip, *a), path::HeadHit::none);
  EXPECT_LE(path::angle_between(*a, support), cone.max_off_support + 1e-12);
  const double r = std::hypot(kTop, kTopRadius), phi = std::atan2(kTopRadius, kTop);
  const double expected = 30 * kDeg - (std::asin(8.0 / r) - phi);  // 16.2°
  EXPECT_NEAR(path::angle_between(*a, support) / kDeg, expected / kDeg, 2.0);
  EXPECT_LT(std::abs(a->y()), std::sin(4 * kDeg)) << "leans back in the plane of the lean: " << a->transpose();
  // The pattern: +Z first, then directions spread over the cap, none outside it.
  EXPECT_EQ(pattern.front(), Vec3::UnitZ());
  for (const Vec3& d : pattern) EXPECT_LE(path::angle_between(d, Vec3::UnitZ()), cone.max_off_support + 1e-12);
}

// A printed wall whose face is the plane x = 8: the eroded cone with axis a reaches
// kTop a_x + kTopRadius sqrt(1 - a_x²) towards it, so it is clear where a_x < sin 13.8°. With
// q' -> q leaning 70° towards the wall, every axis of the HT cone (48.2°) has a_x >= sin 21.8°:
// none is clear. The band beyond it out to 60° holds the clear axes leaning 10-13.8° towards the
// wall; the one nearest to q' -> q is 70 - 13.8 = 56.2° from it. Without the band: nullopt.
TEST(Clearance, WhereTheHtConeHasNoClearAxisTheRelaxedBandGivesTheOneNearestToTheSupport) {
  const part::TriangleHierarchy wall(test::box(8, -40, 0, 11, 40, 30), 0);
  const path::HeadClearance c({&wall}, kCone, kPlate);
  const path::AxisCone cone;
  const Vec3 tip(0, 0, 10), support = leaning(70 * kDeg);
  const double r = std::hypot(kTop, kTopRadius), phi = std::atan2(kTopRadius, kTop);
  const double largest = std::asin(8.0 / r) - phi;  // 13.8°
  ASSERT_NEAR(largest / kDeg, 13.8, 0.1);
  const path::AxisPatterns none = path::axis_patterns(cone, cone.max_off_support, 3000);
  EXPECT_TRUE(none.relaxed.empty());
  EXPECT_FALSE(path::supported_clear_axis(tip, support, support, none, cone, c));
  const path::AxisPatterns band = path::axis_patterns(cone, 60 * kDeg, 3000);
  for (const Vec3& d : band.relaxed) {
    EXPECT_GT(path::angle_between(d, Vec3::UnitZ()), cone.max_off_support - 1e-12);
    EXPECT_LE(path::angle_between(d, Vec3::UnitZ()), 60 * kDeg + 1e-12);
  }
  const std::optional<Vec3> a = path::supported_clear_axis(tip, support, support, band, cone, c);
  ASSERT_TRUE(a);
  EXPECT_EQ(c.check(tip, *a), path::HeadHit::none);
  EXPECT_LT(a->x(), std::sin(largest));
  EXPECT_NEAR(path::angle_between(*a, support) / kDeg, 70 - largest / kDeg, 1.5);
  EXPECT_LT(std::abs(a->y()), std::sin(5 * kDeg)) << "in the plane of the lean: " << a->transpose();
  // Where the cone has a clear axis it wins over the band: q' -> q leaning 30° gives the
  // cone's answer (16.2° back, as above), not a band axis.
  const std::optional<Vec3> b = path::supported_clear_axis(tip, leaning(30 * kDeg), leaning(30 * kDeg), band, cone, c);
  ASSERT_TRUE(b);
  EXPECT_LE(path::angle_between(*b, leaning(30 * kDeg)), cone.max_off_support + 1e-12);
}

namespace {

struct Layer {
  TriangleMesh mesh;
  std::vector<bool> on_boundary;
  Points3 support;
};

// A disk layer of radius 3 at z = 10 about the origin, each point supported from 0.5 mm away
// along -direction (q' = q - 0.5 direction).
Layer ring_layer(const Vec3& direction) {
  Layer l;
  l.mesh = translated(test::disk(3, 12), Vec3(0, 0, 10));
  l.on_boundary.assign(std::size_t(l.mesh.V.rows()), false);
  const Loops border = boundary_loops(l.mesh, std::vector<bool>(std::size_t(l.mesh.F.rows()), true));
  for (auto v : border.data) l.on_boundary[std::size_t(v)] = true;
  l.support = l.mesh.V.rowwise() - 0.5 * direction.normalized().transpose();
  return l;
}

struct Planned {
  std::vector<path::Pass> passes;
  path::PatchStatistics st;
};

Planned plan(const Layer& l, const path::HeadClearance* c) {
  path::LayerPatchView view{2, 10.0, 0, &l.mesh, &l.on_boundary, &l.support, false, c};
  Planned p;
  p.passes = path::plan_patch(view, Vec3(100, 0, 10), path::PathOptions{}, &p.st);
  return p;
}

}  // namespace

// The layer beside the column (its face 10 mm from the layer's centre, 7 to 13 mm from its
// points): upright axes are clear (reach 5.84 mm) and left as they are.
TEST(Clearance, UprightAxesBesideTheColumnAreClearAndUnchanged) {
  const Column column(10.0);
  const path::HeadClearance c(column.surfaces(), kCone, kPlate);
  const Layer l = ring_layer(Vec3::UnitZ());
  const Planned with = plan(l, &c), without = plan(l, nullptr);
  ASSERT_EQ(with.passes.size(), without.passes.size());
  EXPECT_EQ(with.st.clearance.checked, with.st.points);
  EXPECT_GT(with.st.clearance.checked, 100u);
  EXPECT_EQ(with.st.clearance.changed, 0u);
  EXPECT_TRUE(with.st.clearance.unresolved.empty());
  for (std::size_t s = 0; s < with.passes[0].strokes.size(); ++s) {
    EXPECT_EQ(with.passes[0].strokes[s].axes, without.passes[0].strokes[s].axes);
    // Checked and kept: every point's change is recorded as 0 (not left empty, "not checked").
    EXPECT_EQ(with.passes[0].strokes[s].clearance_change, std::vector<double>(with.passes[0].strokes[s].size(), 0.0));
    EXPECT_TRUE(without.passes[0].strokes[s].clearance_change.empty());
  }
}

// The same layer printed with axes leaning 30° towards the column (q' -> q leans): the points
// within 9.9 mm of its face hit it; the chosen axes are clear everywhere, inside the HT cone
// about q' -> q, and those of the points farther than the reach are the paper's.
TEST(Clearance, LeaningAxesBesideTheColumnAreTurnedClear) {
  const Column column(10.0);
  const path::HeadClearance c(column.surfaces(), kCone, kPlate);
  const Vec3 lean = leaning(30 * kDeg);
  const Layer l = ring_layer(lean);
  const Planned without = plan(l, nullptr);
  std::size_t hits = 0;
  for (const auto& s : without.passes[0].strokes)
    for (std::size_t i = 0; i < s.size(); ++i) hits += c.check(s.positions[i], s.axes[i]) != path::HeadHit::none;
  EXPECT_GT(hits, 50u) << "the paper's axes hit the column";

  const Planned with = plan(l, &c);
  // Every point is cleared but, at most, one at the disc's centre: there the innermost ring's
  // beads, laid under axes turned 40-70° off the flat layer's normal, raise their top edges
  // 0.3-0.45 mm above the tips all round the nozzle (the verifier's bead boxes, which the
  // path's beads hold since 2026-12-18), and no axis in the cone clears both them and the column.
  EXPECT_LE(with.st.clearance.unresolved.size(), 1u);
  for (const auto& u : with.st.clearance.unresolved) EXPECT_LT(u.position.head<2>().norm(), 1.0) << u.position.transpose();
  EXPECT_GE(with.st.clearance.changed, hits);
  EXPECT_GT(with.st.clearance.max_change, 15 * kDeg);
  EXPECT_LE(with.st.clearance.max_change, 30 * kDeg + 48.2 * kDeg);
  const path::AxisCone cone;
  // Each point records the angle its axis was turned by, against the plan without clearance
  // (the same axes before it): the viewer marks the points where it is not 0.
  std::size_t recorded = 0;
  ASSERT_EQ(with.passes[0].strokes.size(), without.passes[0].strokes.size());
  for (std::size_t k = 0; k < with.passes[0].strokes.size(); ++k) {
    const auto &s = with.passes[0].strokes[k], &before = without.passes[0].strokes[k];
    ASSERT_EQ(s.clearance_change.size(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_NEAR(s.clearance_change[i], path::angle_between(s.axes[i], before.axes[i]), 1e-12);
      recorded += s.clearance_change[i] > 0;
      if (c.check(s.positions[i], before.axes[i]) != path::HeadHit::none) {
        EXPECT_GT(s.clearance_change[i], 0) << i;
      }
    }
  }
  EXPECT_EQ(recorded, with.st.clearance.changed);
  for (const auto& s : with.passes[0].strokes)
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(c.check(s.positions[i], s.axes[i]), path::HeadHit::none) << s.positions[i].transpose();
      EXPECT_LE(path::angle_between(s.axes[i], lean), cone.max_off_support + 1e-9);
      EXPECT_NEAR(s.axes[i].norm(), 1.0, 1e-12);
    }
}

// q' -> q leaning 65° towards a wall 10 mm off the ring's centre: where the ring comes within
// 8.4 mm of the wall (x > 1.6) no axis of the HT cone clears the cone (see the test above: it
// may lean at most asin(d / r) - φ towards it), the band beyond it does: plan_patch takes it,
// counts those points, and keeps every axis within 60° of q' -> q (which a constant q' -> q
// gives by construction; the turning one below is the test of the bound).
TEST(Clearance, PlanPatchTakesTheRelaxedBandWhereTheConeHasNoClearAxis) {
  const part::TriangleHierarchy wall(test::box(10, -40, 0, 13, 40, 30), 0);
  const path::HeadClearance c({&wall}, kCone, kPlate);
  const Vec3 lean = leaning(65 * kDeg);
  const Planned with = plan(ring_layer(lean), &c);
  EXPECT_GT(with.st.clearance.relaxed, 0u);
  EXPECT_GT(with.st.clearance.max_off_support, 48.2 * kDeg);
  EXPECT_LE(with.st.clearance.max_off_support, 60 * kDeg + 1e-9);
  for (const auto& s : with.passes[0].strokes)
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_LE(path::angle_between(s.axes[i], lean), 60 * kDeg + 1e-9) << i;
}

// A hand-made stroke whose q' -> q leans 65° and turns 60° about +Z from point to point (as the
// horse's did where the band's axes ended 85.6° from it), a wall 7.5 mm away: no axis of the HT
// cone clears the head, the band's do, and Fig. 15's window averages axes chosen about different
// supports. No axis may end farther than the band's 60° from its own point's q' -> q (without
// AxisPatterns::bound the smoothed axes reach 74.5° here).
TEST(Clearance, SmoothingKeepsTheBandsAxesWithinItOnATurningSupport) {
  const part::TriangleHierarchy wall(test::box(7.5, -40, 0, 10.5, 40, 30), 0);
  const path::HeadClearance c({&wall}, kCone, kPlate);
  const path::AxisCone cone;
  const path::AxisPatterns patterns = path::axis_patterns(cone, 60 * kDeg, 60);
  path::Stroke s;
  std::vector<Vec3> support;
  for (int j = 0; j < 9; ++j) {
    const double azimuth = (j - 4) * 60 * kDeg;
    support.emplace_back(std::sin(65 * kDeg) * std::cos(azimuth), std::sin(65 * kDeg) * std::sin(azimuth), std::cos(65 * kDeg));
    s.positions.emplace_back(0, 0.5 * (j - 4), 10);
  }
  s.axes = path::smoothed_axes(support, 2);
  s.thickness.assign(9, 0.5);
  s.extrusion.assign(9, 0.0);
  s.linked.assign(9, false);
  path::ClearanceFigures fig;
  path::clear_stroke_axes(s, support, 2, patterns, cone, c, path::Pass{}, 0, fig);
  EXPECT_GT(fig.relaxed, 0u);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_LE(path::angle_between(s.axes[i], support[i]), 60 * kDeg + 1e-9) << i;
}

// Under a printed roof 3 mm above the layer, wider than the cone can lean out of within the HT
// cone, no axis is clear: every point is reported unresolved, by name, and keeps the paper's axis.
TEST(Clearance, NoClearAxisInTheConeIsReportedUnresolved) {
  const part::TriangleHierarchy roof(translated(test::disk(40, 40), Vec3(0, 0, 13)), 0);
  const path::HeadClearance c({&roof}, kCone, kPlate);
  const Layer l = ring_layer(Vec3::UnitZ());
  const Planned with = plan(l, &c), without = plan(l, nullptr);
  EXPECT_EQ(with.st.clearance.unresolved.size(), with.st.points);
  EXPECT_EQ(with.st.clearance.changed, 0u);
  const path::UnresolvedAxis& u = with.st.clearance.unresolved.front();
  EXPECT_EQ(u.order, 2);
  EXPECT_EQ(u.pass, 1);
  EXPECT_EQ(u.hit, path::HeadHit::material);
  EXPECT_EQ(u.position, with.passes[0].strokes[u.stroke].positions[u.point]);
  EXPECT_EQ(with.passes[0].strokes[0].axes, without.passes[0].strokes[0].axes);
}

// ---- The machine's printhead (common/machine): the whole head, sweeps, presets. ----

namespace {

using test::PointObstacle;

// The first pose of a sweep of `steps` equal steps that hits, or -1.
int first_hit(const machine::HeadChecker& c, const machine::HeadPose& a, const machine::HeadPose& b, int steps,
              const machine::Obstacles& o) {
  for (int s = 0; s <= steps; ++s)
    if (c.check(machine::interpolate(a, b, double(s) / steps), o) != machine::HeadHit::none) return s;
  return -1;
}

const machine::HeadChecker kWholeHead(machine::Printhead{}, machine::HeadCheckOptions{});

}  // namespace

// The default head swept about its axis: the heater block (20 x 12 mm, its centre 4 mm off the
// axis) becomes the cylinder through its farthest corner, radius hypot(14, 6) = 15.23 mm, from
// 10 to 20 mm up; the carriage a cylinder of 11.5 mm from 21 to 47 mm. Reach: the carriage's top
// rim, hypot(47, 11.5) = 48.4 mm.
TEST(Printhead, DefaultHeadSweptAboutItsAxis) {
  const auto env = machine::swept_envelope(machine::Printhead{});
  ASSERT_EQ(env.size(), 3u);
  EXPECT_NEAR(env[0].r1, 0.5 + 10 * std::tan(30 * kDeg), 1e-12);
  EXPECT_NEAR(env[1].r0, std::hypot(14.0, 6.0), 1e-12);
  EXPECT_DOUBLE_EQ(env[1].z0, 10);
  EXPECT_DOUBLE_EQ(env[1].z1, 20);
  EXPECT_DOUBLE_EQ(env[2].r0, 11.5);
  EXPECT_NEAR(kWholeHead.reach(), std::hypot(47.0, 11.5), 1e-12);
  machine::Printhead bad;
  bad.nozzle.length = 0;
  EXPECT_THROW(machine::swept_envelope(bad), std::invalid_argument);
}

// A point 1 mm above the top of the eroded cone's reach but inside the swept block: the cone
// alone is clear, the whole head hits. Points just inside and outside the block's eroded
// cylinder (radius 15.23 - 0.25) bracket it to the resolution.
TEST(Printhead, HeaterBlockIsPartOfTheHead) {
  const machine::HeadPose up{Vec3::Zero(), Vec3::UnitZ()};
  const double r = std::hypot(14.0, 6.0) - 0.25;
  EXPECT_EQ(kWholeHead.check(up, PointObstacle(Vec3(r - 0.15, 0, 15))), machine::HeadHit::material);
  EXPECT_EQ(kWholeHead.check(up, PointObstacle(Vec3(0, r - 0.15, 15))), machine::HeadHit::material);
  EXPECT_EQ(kWholeHead.check(up, PointObstacle(Vec3(r + 0.05, 0, 15))), machine::HeadHit::none);
  EXPECT_EQ(kCone.check(up, PointObstacle(Vec3(r - 0.15, 0, 15))), machine::HeadHit::none);
  // Inside the cone, 0.3 mm from its side (deeper than the tolerance): a hit for both.
  const double side = 0.5 + 5 * std::tan(30 * kDeg) - 0.3 / std::cos(30 * kDeg);
  EXPECT_EQ(kCone.check(up, PointObstacle(Vec3(side, 0, 5))), machine::HeadHit::material);
  // 0.2 mm into it (shallower than the tolerance 0.25, deeper than 0.25 - 0.1): clear.
  const double shallow = 0.5 + 5 * std::tan(30 * kDeg) - 0.1 / std::cos(30 * kDeg);
  EXPECT_EQ(kCone.check(up, PointObstacle(Vec3(shallow, 0, 5))), machine::HeadHit::none);
}

// A column of layers up to 30 mm, its face 10 mm from the tip at z = 10: the cone alone is
// clear upright (its reach 5.84 mm), the whole head is not (the swept block reaches 15.0 mm
// at 10-20 mm above the tip, where the column stands). A column only 14 mm high stays under
// the block upright (its bottom 20.25 mm up); leaning 30° towards it the block's bottom cap
// comes down to 12.6 mm over the column's far side (x = 16): a hit, which the cone (up to
// x = 9.93) alone is not.
TEST(Printhead, WholeHeadBesideAColumnHitsWhereTheConeAloneIsClear) {
  const Column tall(10.0);
  const path::HeadClearance cone(tall.surfaces(), kCone, kPlate), whole(tall.surfaces(), kWholeHead, kPlate);
  const Vec3 tip(0, 0, 10);
  EXPECT_EQ(cone.check(tip, Vec3::UnitZ()), path::HeadHit::none);
  EXPECT_EQ(whole.check(tip, Vec3::UnitZ()), path::HeadHit::material);
  std::vector<part::TriangleHierarchy> low;
  for (int k = 0; k <= 28; ++k) low.emplace_back(translated(test::disk(3, 12), Vec3(13, 0, 0.5 * k)), 0);
  std::vector<const part::TriangleHierarchy*> low_surfaces;
  for (const auto& l : low) low_surfaces.push_back(&l);
  const path::HeadClearance beside_low(low_surfaces, kWholeHead, kPlate);
  EXPECT_EQ(beside_low.check(tip, Vec3::UnitZ()), path::HeadHit::none);
  EXPECT_EQ(beside_low.check(tip, leaning(30 * kDeg)), path::HeadHit::material);
  EXPECT_EQ(beside_low.check(tip, leaning(-30 * kDeg)), path::HeadHit::none);
  const path::HeadClearance cone_low(low_surfaces, kCone, kPlate);
  EXPECT_EQ(cone_low.check(tip, leaning(30 * kDeg)), path::HeadHit::none);
}

// The plate: a tilted axis dips the head under it. With the tip 2 mm up and the axis tilted by
// t, the swept block's lowest rim (eroded: 10.25 mm up, radius 14.98) is at
// 2 + 10.25 cos t - 14.98 sin t: under the plate beyond t = 40.7°, while the cone alone
// (kTop, kTopRadius) stays above it up to 69.2°. Beyond the plate's edge nothing is hit.
TEST(Printhead, TiltedHeadDipsUnderThePlate) {
  const PointObstacle nothing(Vec3(1e6, 0, 0));
  const double rb = std::hypot(14.0, 6.0) - 0.25, zb = 10.25;
  const double block_crossing = std::asin(2 / std::hypot(zb, rb)) + std::atan2(zb, rb);
  const double cone_crossing = std::asin(2 / std::hypot(kTop, kTopRadius)) + std::atan2(kTop, kTopRadius);
  ASSERT_NEAR(block_crossing / kDeg, 40.7, 0.1);
  ASSERT_NEAR(cone_crossing / kDeg, 69.2, 0.1);
  const path::HeadClearance whole({}, kWholeHead, kPlate), cone({}, kCone, kPlate);
  for (const double t : {0.0, 30.0, block_crossing / kDeg - 1, block_crossing / kDeg + 1, 60.0, 70.0}) {
    SCOPED_TRACE(t);
    const Vec3 tip(0, 0, 2), a = leaning(t * kDeg);
    EXPECT_EQ(whole.check(tip, a), t * kDeg < block_crossing ? path::HeadHit::none : path::HeadHit::plate);
    EXPECT_EQ(cone.check(tip, a), t * kDeg < cone_crossing ? path::HeadHit::none : path::HeadHit::plate);
  }
  machine::BuildPlate small;
  small.radius = 20;
  const path::HeadClearance beyond({}, kWholeHead, small);
  EXPECT_EQ(beyond.check(Vec3(0, 0, 2), leaning(-60 * kDeg)), path::HeadHit::plate);      // the head over the plate
  EXPECT_EQ(beyond.check(Vec3(-19, 0, 2), leaning(-60 * kDeg)), path::HeadHit::none);     // leaning out past its edge
}

// The sweep: the tip moving 20 mm under a point 5 mm up (inside the cone's middle, 3.1 mm wide
// there), or the axis turning from -60° to +60° about the tip under it. Both end poses are
// clear, a pose between them hits, and sweep_steps' spacing finds it: 40 steps for 20 mm
// (0.5 mm each), reach · 120° / 0.5 mm for the turn.
TEST(Printhead, SweepCatchesACollisionBothEndPosesMiss) {
  const PointObstacle point(Vec3(0, 0, 5));
  const machine::HeadPose a{Vec3(-10, 0, 0), Vec3::UnitZ()}, b{Vec3(10, 0, 0), Vec3::UnitZ()};
  EXPECT_EQ(kWholeHead.check(a, point), machine::HeadHit::none);
  EXPECT_EQ(kWholeHead.check(b, point), machine::HeadHit::none);
  const int steps = kWholeHead.sweep_steps(a, b, 0.25);
  EXPECT_EQ(steps, 40);
  EXPECT_GT(first_hit(kWholeHead, a, b, steps, point), 0);
  EXPECT_EQ(first_hit(kWholeHead, a, b, 1, point), -1) << "the ends alone miss it";

  const PointObstacle above(Vec3(0, 0, 8));
  const machine::HeadPose l{Vec3::Zero(), leaning(-60 * kDeg)}, r{Vec3::Zero(), leaning(60 * kDeg)};
  EXPECT_EQ(kCone.check(l, above), machine::HeadHit::none);
  EXPECT_EQ(kCone.check(r, above), machine::HeadHit::none);
  const int turn = kCone.sweep_steps(l, r, 0.25);
  EXPECT_EQ(turn, static_cast<int>(std::ceil(kCone.reach() * 120 * kDeg / 0.5)));
  EXPECT_GT(first_hit(kCone, l, r, turn, above), 0);
  EXPECT_EQ(first_hit(kCone, l, r, 1, above), -1);
}

// Presets: bc-table (the default) and ac-table parse into their kinematics; keys adjust them;
// a robot preset is refused (exit 2, one line saying so), as is a bad key, by --check-params.
TEST(Machine, PresetsParseAndRobotsAreRefused) {
  const auto machine_of = [](const std::vector<std::string>& sets) {
    return machine::machine_from(machine::resolve_machine_params(load_pipeline({}, sets)));
  };
  const machine::Machine bc = machine_of({});
  EXPECT_EQ(bc.preset, "bc-table");
  EXPECT_EQ(bc.table.kinematics, "bc");
  EXPECT_EQ(bc.table.tilt_letter, "B");
  EXPECT_NEAR(bc.table.max_tilt(), 120 * kDeg, 1e-12);
  ASSERT_TRUE(bc.head.block && bc.head.carriage);
  const machine::Machine ac = machine_of({"machine.preset=ac-table", "machine.tilt_limits_deg=[-30, 100]"});
  EXPECT_EQ(ac.table.kinematics, "ac");
  EXPECT_EQ(ac.table.tilt_letter, "A");
  EXPECT_NEAR(ac.table.max_tilt(), 100 * kDeg, 1e-12);
  const machine::Machine none = machine_of({"machine.kinematics=none", "machine.block=false", "machine.plate_shape=rectangle"});
  EXPECT_EQ(none.table.kinematics, "none");
  EXPECT_FALSE(none.head.block);
  EXPECT_EQ(none.plate.shape, machine::BuildPlate::Shape::rectangle);
  EXPECT_NEAR(none.plate.distance(Vec3(150, 0, 5)), std::hypot(50.0, 5.0), 1e-12);

  // The robots (issue 19): no table, their arm and frames; a bad robot key is refused by name.
  for (const std::string robot : {"ur5-part", "ur5e-tool", "ur10e-tool", "kuka-kr6-tool", "abb-irb1200-tool"}) {
    const machine::Machine m = machine_of({"machine.preset=" + robot});
    EXPECT_EQ(m.table.kinematics, "none") << robot;
    ASSERT_TRUE(m.robot) << robot;
    EXPECT_EQ(m.robot->preset, robot);
    EXPECT_EQ(m.robot->ur.has_value(), robot.starts_with("ur")) << robot;
    EXPECT_EQ(m.robot->mount, robot == "ur5-part" ? machine::RobotMount::part : machine::RobotMount::tool);
    EXPECT_FALSE(machine_of({"machine.preset=" + robot, "machine.kinematics=none"}).robot) << "none: no program";
    for (const std::string stage : {"isolayer-path", "isolayer-post", "isolayer-verify"}) {
      EXPECT_EQ(test::run_program(stage, {"--check-params", "--set", "machine.preset=" + robot}).status, 0) << stage << " " << robot;
      const test::Run r = test::run_program(stage, {"--check-params", "--set", "machine.preset=" + robot, "--set",
                                                    "machine.robot_tcp_mm_deg=[0, 0, 120]"});
      EXPECT_EQ(r.status, kExitBadInput) << stage << " " << robot;
      EXPECT_NE(r.err.find("machine.robot_tcp_mm_deg"), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
  }
  const machine::Machine moved = machine_of({"machine.preset=ur5e-tool", "machine.robot_fixed_frame_mm_deg=[100, -300, 20, 90, 0, 0]",
                                             "machine.robot_turn_deg=30"});
  EXPECT_LT((moved.robot->fixed * Vec3(1, 0, 0) - Vec3(100, -299, 20)).norm(), 1e-12) << "A turns about z";
  EXPECT_NEAR(*moved.robot->options.turn, 30 * kDeg, 1e-15);
  EXPECT_EQ(test::run_program("isolayer-post", {"--check-params", "--set", "machine.robot_singular_deg=60"}).status, kExitBadInput);
  const test::Run bad = test::run_program("isolayer-path", {"--check-params", "--set", "machine.carriage_span_mm=[30, 20]"});
  EXPECT_EQ(bad.status, kExitBadInput);
  EXPECT_NE(bad.err.find("machine.carriage_span_mm"), std::string::npos) << bad.err;
}
