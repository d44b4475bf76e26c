// The contours stage: loops (Eq. 3-5), their grouping into patches, Eq. 10 level choice.
#include <gtest/gtest.h>

#include "cli.h"
#include "contours.h"
#include "contours_io.h"
#include "csg.h"
#include "field.h"
#include "h5file.h"
#include "mesh_io.h"
#include "shapes.h"

using namespace isolayer;

namespace {

struct Prepared {
  field::FieldResult field;
  std::unique_ptr<contours::FieldSurface> surface;
};

// Held by pointer: the surface refers to the field's arrays, which must not move.
std::unique_ptr<Prepared> prepare_ptr(const TriangleMesh& m, field::RemeshMode remesh = field::RemeshMode::Never,
                                      field::FieldMethod method = field::FieldMethod::Heat) {
  auto p = std::make_unique<Prepared>();
  field::FieldOptions o;
  o.remesh = remesh;
  o.method = method;
  p->field = field::compute_field(m, o, "test");
  p->surface = std::make_unique<contours::FieldSurface>(p->field.mesh, p->field.delta, p->field.normals);
  return p;
}

std::vector<contours::Level> levels_of(const Prepared& p, double tau0 = 0.5) {
  contours::ContoursOptions o;
  o.choice.target_thickness = tau0;
  return contours::compute_levels(*p.surface, contours::base_layer(p.field.mesh, p.field.base.l0.data), o);
}

// Patches per level at the level nearest to height z (by the mean z of its points).
std::size_t patches_near_height(const std::vector<contours::Level>& levels, double z) {
  std::size_t best = 0;
  double gap = 1e9;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    double mean = 0;
    long n = 0;
    for (const auto& loop : levels[k].contour.loops) {
      mean += loop.points.col(2).sum();
      n += loop.points.rows();
    }
    if (n && std::abs(mean / n - z) < gap) {
      gap = std::abs(mean / n - z);
      best = k;
    }
  }
  return levels[best].patches.size();
}

}  // namespace

TEST(Contours, CylinderLevelsAreFlatRingsAtTheirHeight) {
  const auto pp = prepare_ptr(test::cylinder(10, 20, 64, 40));
  const Prepared& p = *pp;
  const auto levels = levels_of(p);
  ASSERT_GT(levels.size(), 30u);
  for (const auto& l : levels) {
    ASSERT_EQ(l.patches.size(), 1u);
    if (l.delta >= 20) continue;  // past the rim the levels run across the top disk
    const auto& loop = l.contour.loops.front();
    EXPECT_NEAR(loop.points.col(2).maxCoeff(), l.delta, 1e-6);
    EXPECT_NEAR(loop.points.col(2).minCoeff(), l.delta, 1e-6);
    // On a vertical wall Eq. 10 gives τ̄ = Δδ: the interval is τ0 from the first iteration.
    if (l.delta < 19) {
      EXPECT_NEAR(l.interval, 0.5, 1e-9);
      EXPECT_NEAR(l.mean_thickness, 0.5, 0.005);
    }
    EXPECT_NEAR(std::abs(l.patches.front().frame.dp.z()), 1.0, 1e-9);
    EXPECT_GT(l.patches.front().frame.dp.z(), 0) << "d_p points towards growth";
  }
}

TEST(Contours, LoopsAreClosedConsistentlyOrientedAndOnTheirEdges) {
  const auto pp = prepare_ptr(test::hemisphere(15, 64, 32));
  const Prepared& p = *pp;
  const auto levels = levels_of(p);
  for (const auto& l : levels)
    for (const auto& loop : l.contour.loops) {
      ASSERT_EQ(loop.points.rows(), static_cast<Eigen::Index>(loop.edges.size()));
      for (Eigen::Index i = 0; i < loop.points.rows(); ++i) {
        const auto [a, b] = loop.edges[static_cast<std::size_t>(i)];
        EXPECT_LT(p.field.delta(a), l.delta);
        EXPECT_GE(p.field.delta(b), l.delta);
        EXPECT_GT((loop.points.row(i) - loop.points.row((i + 1) % loop.points.rows())).norm(), 0) << "no duplicate";
      }
      // Counter-clockwise seen from above (the part grows upwards on a dome).
      double area = 0;
      for (Eigen::Index i = 0, n = loop.points.rows(); i < n; ++i)
        area += loop.points(i, 0) * loop.points((i + 1) % n, 1) - loop.points((i + 1) % n, 0) * loop.points(i, 1);
      EXPECT_GT(area, 0);
    }
}

TEST(Contours, ALevelThroughVerticesGivesEachVertexOnce) {
  // δ* = z on a cylinder with rings of vertices up the wall: a level equal to a ring's
  // height runs exactly through its 48 vertices.
  const auto pp = prepare_ptr(test::cylinder(10, 20, 48, 40), field::RemeshMode::Never, field::FieldMethod::Height);
  const Prepared& p = *pp;
  double ring_z = 0;
  for (Eigen::Index i = 0; i < p.field.mesh.V.rows(); ++i)
    if (std::abs(p.field.mesh.V(i, 2) - 3.0) < 1e-6) ring_z = p.field.mesh.V(i, 2);
  ASSERT_GT(ring_z, 0);
  const auto c = p.surface->contour(ring_z);
  ASSERT_EQ(c.loops.size(), 1u);
  EXPECT_EQ(c.loops.front().points.rows(), 48);
  for (Eigen::Index i = 0; i < 48; ++i) EXPECT_EQ(c.loops.front().points(i, 2), ring_z);
  // Just above and below the ring: still one closed loop, of 96 points (two per quad).
  EXPECT_EQ(p.surface->contour(ring_z + 1e-9).loops.size(), 1u);
  EXPECT_EQ(p.surface->contour(ring_z - 1e-9).loops.size(), 1u);
}

TEST(Contours, TubeGivesOneAnnulusPatchPerLevel) {
  const auto pp = prepare_ptr(test::tube(6, 10, 20, 64, 40));
  const Prepared& p = *pp;
  const auto levels = levels_of(p);
  for (const auto& l : levels) {
    if (l.delta > 19) continue;  // the top annulus, where the field runs across
    ASSERT_EQ(l.patches.size(), 1u) << "at δ = " << l.delta;
    EXPECT_EQ(l.patches.front().loops.size(), 2u) << "outer loop and one hole";
  }
}

TEST(Contours, YBranchHasOnePatchBelowTheForkAndTwoAbove) {
  const TriangleMesh stem = test::box(-4, -4, 0, 4, 4, 20);
  const TriangleMesh left = test::rotated_about_y(test::box(-3, -3.5, 16, 3, 3.5, 40), -35, 0, 18);
  const TriangleMesh right = test::rotated_about_y(test::box(-3, -3.5, 16, 3, 3.5, 40), 35, 0, 18);
  const auto pp = prepare_ptr(test::mesh_union(test::mesh_union(stem, left), right), field::RemeshMode::Always);
  const Prepared& p = *pp;
  const auto levels = levels_of(p);
  EXPECT_EQ(patches_near_height(levels, 8), 1u);
  EXPECT_EQ(patches_near_height(levels, 32), 2u);
}

TEST(Contours, TwoFeetGiveTwoPatchesUntilTheyJoin) {
  const TriangleMesh legs = test::combined(test::box(-12, -3, 0, -6, 3, 15), test::box(6, -3, 0, 12, 3, 15));
  const TriangleMesh body = test::box(-14, -4, 14, 14, 4, 24);
  const auto pp = prepare_ptr(test::mesh_union(test::box(-12, -3, 0, -6, 3, 15), test::mesh_union(body, test::box(6, -3, 0, 12, 3, 15))),
                         field::RemeshMode::Always);
  const Prepared& p = *pp;
  EXPECT_EQ(p.field.base.l0.count(), 2u);
  const auto levels = levels_of(p);
  EXPECT_EQ(patches_near_height(levels, 7), 2u);
  EXPECT_EQ(patches_near_height(levels, 22), 1u);
  (void)legs;
}

TEST(Contours, UprightRingGivesTwoPatchesBesideTheHoleNeverOneAcrossIt) {
  const TriangleMesh frame = test::mesh_difference(test::box(-20, -5, 0, 20, 5, 40), test::box(-10, -6, 10, 10, 6, 30));
  const auto pp = prepare_ptr(frame, field::RemeshMode::Always);
  const Prepared& p = *pp;
  const auto levels = levels_of(p);
  // Between the hole's floor and ceiling each pillar is a patch of its own; a patch
  // reaching from one pillar to the other would span the hole. (The hole's floor, whose
  // centre line is farthest from its edges, adds small patches at its local maxima.)
  int checked = 0;
  for (const auto& l : levels) {
    const double z = l.contour.loops.front().points.col(2).mean();
    if (z < 15 || z > 27) continue;
    ++checked;
    int pillars = 0;
    for (const auto& patch : l.patches) {
      double lo = 1e9, hi = -1e9;
      for (int i : patch.loops) {
        lo = std::min(lo, l.contour.loops[static_cast<std::size_t>(i)].points.col(0).minCoeff());
        hi = std::max(hi, l.contour.loops[static_cast<std::size_t>(i)].points.col(0).maxCoeff());
      }
      EXPECT_FALSE(lo < -9 && hi > 9) << "a patch spans the hole at δ = " << l.delta;
      pillars += lo < -15 || hi > 15;
    }
    EXPECT_EQ(pillars, 2) << "at δ = " << l.delta;
  }
  EXPECT_GT(checked, 10);
}

TEST(Contours, ArtefactRoundTripsAndConformsToItsSchema) {
  const auto pp = prepare_ptr(test::tube(6, 10, 12, 48, 24));
  const Prepared& p = *pp;
  const auto levels = levels_of(p);
  const auto path = test::temp_dir("contours") / "contours.h5";
  contours::write_contours(path, levels, {"contours", "i", "p", ""});
  EXPECT_NO_THROW(h5::Reader(path).validate("contours"));
  const auto back = contours::read_contours(path);
  ASSERT_EQ(back.size(), levels.size());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    EXPECT_EQ(back[k].delta, levels[k].delta);
    ASSERT_EQ(back[k].patches.size(), levels[k].patches.size());
    for (std::size_t q = 0; q < levels[k].patches.size(); ++q) {
      const auto& a = levels[k].patches[q];
      const auto& b = back[k].patches[q];
      ASSERT_EQ(a.loops.size(), b.loops.size());
      EXPECT_EQ(a.frame.dp, b.frame.dp);
      for (std::size_t j = 0; j < a.loops.size(); ++j)
        EXPECT_EQ(levels[k].contour.loops[static_cast<std::size_t>(a.loops[j])].points,
                  back[k].contour.loops[static_cast<std::size_t>(b.loops[j])].points);
    }
  }
}

TEST(Contours, FourLegsHaveOnePatchPerLegNearTheGround) {
  const auto loaded = read_solid(test::model("four_legs.stl"));
  const auto pp = prepare_ptr(loaded.mesh, field::RemeshMode::Auto);
  const Prepared& p = *pp;
  EXPECT_EQ(p.field.base.l0.count(), 4u) << "four feet";
  const auto levels = levels_of(p);
  EXPECT_EQ(levels.front().patches.size(), 4u);
}
