// Head clearance in the path stage (issue 15, "Avoiding"): the nozzle cone against printed
// surfaces and the plate with analytic answers, and the axes plan_patch chooses beside a printed
// column: the paper's axis where the head is clear, the nearest clear axis in the HT cone where
// it is not, unresolved where none is.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "clear_axes.h"
#include "head_clearance.h"
#include "mesh_geometry.h"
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

// The default head: tip radius 0.5 shrunk by 0.25, 30°, 10 mm. Its rim at the top has the
// radius R(L) = 0.25 + 10 tan 30°.
const path::HeadCone kHead;
const double kTopRadius = 0.25 + 10 * std::tan(30 * kDeg);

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

// The cone's lowest point is on its tip rim or its top rim: with the tip h above a printed
// plane (or the plate) and the axis tilted by t, the top rim dips to h + L cos t - R(L) sin t.
// For h = 0.5 that crosses the plane at t = 61.4°; the tip rim (h - 0.25 sin t) never comes
// within the resolution (0.1 mm) of it. Near the crossing the rim moves 0.2 mm a degree.
TEST(Clearance, TiltedConeMeetsAPlaneAndThePlateWhereItsRimDipsUnderThem) {
  const double h = 0.5;
  const double crossing = [&] {  // solve h + L cos t = R(L) sin t
    const double r = std::hypot(10.0, kTopRadius), phi = std::atan2(10.0, kTopRadius);
    return std::asin(h / r) + phi;
  }();
  ASSERT_NEAR(crossing / kDeg, 61.4, 0.1);
  const part::TriangleHierarchy plane(translated(test::disk(40, 40), Vec3(0, 0, 5)), 0);
  const path::HeadClearance on_plane({&plane}, kHead), on_plate({}, kHead);
  for (const double t : {0.0, 30.0, 55.0, crossing / kDeg - 1.5, crossing / kDeg + 1.5, 70.0, 85.0}) {
    const Vec3 a(std::sin(t * kDeg), 0, std::cos(t * kDeg));
    const bool clear = t * kDeg < crossing;
    EXPECT_EQ(on_plane.check(Vec3(0, 0, 5 + h), a), clear ? path::HeadHit::none : path::HeadHit::material) << t;
    EXPECT_EQ(on_plate.check(Vec3(0, 0, h), a), clear ? path::HeadHit::none : path::HeadHit::plate) << t;
  }
  // A tip under the plane's surface: the tip disc itself is in the material.
  EXPECT_EQ(on_plane.check(Vec3(0, 0, 4.8), Vec3::UnitZ()), path::HeadHit::material);
  // Nothing printed: the plane's hierarchy far below the head is not reached.
  EXPECT_EQ(on_plane.check(Vec3(0, 0, 30), leaning(40 * kDeg)), path::HeadHit::none);
}

// Beside the column whose face is 8 mm away, the cone tilted by β towards it reaches
// L sin β + R(L) cos β towards it: 6.02 mm upright (clear), 10.2 mm at 30° (a hit); the largest
// clear tilt towards it is where that reach is 8 mm: β = 12.2°.
TEST(Clearance, ConeLeaningTowardsAColumnHitsItUprightIsClear) {
  const Column column(8.0);
  const path::HeadClearance c(column.surfaces(), kHead);
  const Vec3 tip(0, 0, 10);
  const double r = std::hypot(10.0, kTopRadius), phi = std::atan2(kTopRadius, 10.0);
  const double largest = std::asin(8.0 / r) - phi;
  ASSERT_NEAR(largest / kDeg, 12.2, 0.1);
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
// nearest to it is in the plane of the lean at the largest clear tilt, 17.8° from it (within
// the candidate pattern's spacing), inside the HT cone (48.2°) about q' -> q.
TEST(Clearance, NearestClearAxisInTheHtConeLeansBackFromTheColumn) {
  const Column column(8.0);
  const path::HeadClearance c(column.surfaces(), kHead);
  const path::AxisCone cone;
  const Vec3 tip(0, 0, 10), support = leaning(30 * kDeg);
  const auto pattern = path::cap_directions(cone.max_off_support, 3000);  // about 1.5° apart
  const std::optional<Vec3> a = path::nearest_clear_axis(tip, support, support, pattern, cone, c);
  ASSERT_TRUE(a);
  EXPECT_EQ(c.check(tip, *a), path::HeadHit::none);
  EXPECT_LE(path::angle_between(*a, support), cone.max_off_support + 1e-12);
  const double r = std::hypot(10.0, kTopRadius), phi = std::atan2(kTopRadius, 10.0);
  const double expected = 30 * kDeg - (std::asin(8.0 / r) - phi);  // 17.8°
  EXPECT_NEAR(path::angle_between(*a, support) / kDeg, expected / kDeg, 2.0);
  EXPECT_LT(std::abs(a->y()), std::sin(4 * kDeg)) << "leans back in the plane of the lean: " << a->transpose();
  // The pattern: +Z first, then directions spread over the cap, none outside it.
  EXPECT_EQ(pattern.front(), Vec3::UnitZ());
  for (const Vec3& d : pattern) EXPECT_LE(path::angle_between(d, Vec3::UnitZ()), cone.max_off_support + 1e-12);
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
// points): upright axes are clear (reach 6.02 mm) and left as they are.
TEST(Clearance, UprightAxesBesideTheColumnAreClearAndUnchanged) {
  const Column column(10.0);
  const path::HeadClearance c(column.surfaces(), kHead);
  const Layer l = ring_layer(Vec3::UnitZ());
  const Planned with = plan(l, &c), without = plan(l, nullptr);
  ASSERT_EQ(with.passes.size(), without.passes.size());
  EXPECT_EQ(with.st.clearance.checked, with.st.points);
  EXPECT_GT(with.st.clearance.checked, 100u);
  EXPECT_EQ(with.st.clearance.changed, 0u);
  EXPECT_TRUE(with.st.clearance.unresolved.empty());
  for (std::size_t s = 0; s < with.passes[0].strokes.size(); ++s)
    EXPECT_EQ(with.passes[0].strokes[s].axes, without.passes[0].strokes[s].axes);
}

// The same layer printed with axes leaning 30° towards the column (q' -> q leans): the points
// within 10.2 mm of its face hit it; the chosen axes are clear everywhere, inside the HT cone
// about q' -> q, and those of the points farther than the reach are the paper's.
TEST(Clearance, LeaningAxesBesideTheColumnAreTurnedClear) {
  const Column column(10.0);
  const path::HeadClearance c(column.surfaces(), kHead);
  const Vec3 lean = leaning(30 * kDeg);
  const Layer l = ring_layer(lean);
  const Planned without = plan(l, nullptr);
  std::size_t hits = 0;
  for (const auto& s : without.passes[0].strokes)
    for (std::size_t i = 0; i < s.size(); ++i) hits += c.check(s.positions[i], s.axes[i]) != path::HeadHit::none;
  EXPECT_GT(hits, 50u) << "the paper's axes hit the column";

  const Planned with = plan(l, &c);
  EXPECT_TRUE(with.st.clearance.unresolved.empty());
  EXPECT_GE(with.st.clearance.changed, hits);
  EXPECT_GT(with.st.clearance.max_change, 15 * kDeg);
  EXPECT_LE(with.st.clearance.max_change, 30 * kDeg + 48.2 * kDeg);
  const path::AxisCone cone;
  for (const auto& s : with.passes[0].strokes)
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(c.check(s.positions[i], s.axes[i]), path::HeadHit::none) << s.positions[i].transpose();
      EXPECT_LE(path::angle_between(s.axes[i], lean), cone.max_off_support + 1e-9);
      EXPECT_NEAR(s.axes[i].norm(), 1.0, 1e-12);
    }
}

// Under a printed roof 3 mm above the layer, wider than the cone can lean out of within the HT
// cone, no axis is clear: every point is reported unresolved, by name, and keeps the paper's axis.
TEST(Clearance, NoClearAxisInTheConeIsReportedUnresolved) {
  const part::TriangleHierarchy roof(translated(test::disk(40, 40), Vec3(0, 0, 13)), 0);
  const path::HeadClearance c({&roof}, kHead);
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
