// Remeshing never breaks a valid mesh: check_remeshed finds what the remesher breaks, and
// remeshed() keeps the input as given there. The hard parts are OpenSCAD meshes kept in
// tests/data/remesh/ with their .scad sources (twist_fins came out self-intersecting from
// the remesher before these checks, whole or cut at z = 1.3).
#include <gtest/gtest.h>

#include <filesystem>

#include "error.h"
#include "field.h"
#include "mesh_io.h"
#include "remesh_check.h"
#include "shapes.h"

using namespace isolayer;

namespace {

const std::filesystem::path kParts = std::filesystem::path(ISOLAYER_SOURCE_DIR) / "tests" / "data" / "remesh";

TriangleMesh part(const std::string& name) { return read_solid(kParts / (name + ".off")).mesh; }

// The prepared mesh compute_field starts from before remeshing: cut (if asked), on z = 0.
TriangleMesh unremeshed(const TriangleMesh& input, field::FieldOptions o) {
  o.remesh = field::RemeshMode::Never;
  return field::compute_field(input, o, "part").mesh;
}

}  // namespace

TEST(RemeshCheck, AMeshAgainstItselfHasNoDefects) {
  const TriangleMesh m = test::cylinder(10, 20, 48, 10);
  const auto d = field::check_remeshed(m, m, 1e-9);
  EXPECT_TRUE(d.ok());
  EXPECT_EQ(d.hausdorff_mm, 0.0);
  EXPECT_TRUE(d.where.empty());
}

TEST(RemeshCheck, AVertexMovedOffTheSurfaceIsFarByTheDistanceToTheMovedFan) {
  // The centre of the cylinder's top (z = 20, a fan of 48 faces out to the ring at r = 5)
  // raised by 0.6 mm: the farthest sample is the old centre, below the new apex, at the
  // distance from it to the plane of a raised fan face, 0.6 d / sqrt(d² + 0.6²) with
  // d = 5 cos(π/48) the distance from the axis to the face's outer edge. (The raised centre
  // is not sampled: the remesher puts its vertices on the input.)
  const TriangleMesh cyl = test::cylinder(10, 20, 48, 10);
  TriangleMesh moved = cyl;
  int raised = 0;
  for (Eigen::Index v = 0; v < moved.V.rows(); ++v)
    if (moved.V(v, 2) == 20.0 && std::hypot(moved.V(v, 0), moved.V(v, 1)) < 1e-12) moved.V(v, 2) += 0.6, ++raised;
  ASSERT_EQ(raised, 1);
  const double d = 5 * std::cos(M_PI / 48), expected = 0.6 * d / std::hypot(d, 0.6);
  const auto tight = field::check_remeshed(cyl, moved, 0.1);
  EXPECT_FALSE(tight.ok());
  EXPECT_EQ(tight.crossing_pairs, 0u);
  // The old centre, and the 48 centroids of each fan 0.2 mm from the other fan (0.199 mm
  // the old ones from the tilted raised faces).
  EXPECT_EQ(tight.far_points, 1u + 2u * 48u);
  EXPECT_NEAR(tight.hausdorff_mm, expected, 1e-9);
  const auto loose = field::check_remeshed(cyl, moved, 0.7);
  EXPECT_TRUE(loose.ok());
  EXPECT_NEAR(loose.hausdorff_mm, expected, 1e-9);
}

TEST(RemeshCheck, AVertexPushedThroughTheOppositeWallCrosses) {
  // A thin slab 1 mm thick; one top vertex pushed down to z = -0.5, through the bottom.
  TriangleMesh slab = test::cylinder(10, 1, 32, 1);
  TriangleMesh broken = slab;
  Eigen::Index top = -1;
  for (Eigen::Index v = 0; v < slab.V.rows(); ++v)
    if (slab.V(v, 2) == 1.0 && std::hypot(slab.V(v, 0), slab.V(v, 1)) < 1e-9) top = v;
  ASSERT_GE(top, 0) << "the cylinder has a centre vertex on its top";
  broken.V(top, 2) = -0.5;
  const auto d = field::check_remeshed(slab, broken, 10.0);
  EXPECT_GT(d.crossing_pairs, 0u);
  EXPECT_FALSE(d.ok());
  EXPECT_FALSE(d.global());
  EXPECT_FALSE(d.where.empty());
}

TEST(RemeshCheck, AnInsideOutSurfaceIsAGlobalDefect) {
  const TriangleMesh box = test::box(0, 0, 0, 10, 10, 10);
  TriangleMesh inverted = box;
  inverted.F.col(1).swap(inverted.F.col(2));
  const auto d = field::check_remeshed(box, inverted, 1.0);
  EXPECT_TRUE(d.inward);
  EXPECT_TRUE(d.global());
  EXPECT_FALSE(d.ok());
}

TEST(Remeshing, TwistedFinsThatCrossedBeforeComeOutValidAndClose) {
  const TriangleMesh input = part("twist_fins");
  const field::FieldOptions o;  // remesh auto, edge 1 mm
  const TriangleMesh before = unremeshed(input, o);
  const auto f = field::compute_field(input, o, "twist_fins");
  EXPECT_NO_THROW(check_solid(f.mesh, "twist_fins remeshed"));
  const auto& r = f.remesh;
  // The first remeshing crossed itself (this part's reason to be here), the regions around
  // the crossings were kept as given, and the rest was remeshed.
  EXPECT_GT(r.first_crossing_pairs, 0u);
  EXPECT_GE(r.attempts, 2);
  EXPECT_GT(r.faces_kept, 0u);
  EXPECT_GT(r.regions_kept, 0u);
  EXPECT_FALSE(r.kept_input);
  EXPECT_GT(r.faces_remeshed, 0u);
  EXPECT_GT(r.faces_after, r.faces_before);
  const auto d = field::check_remeshed(before, f.mesh, r.tolerance);
  EXPECT_TRUE(d.ok()) << d.crossing_pairs << " crossings, " << d.far_points << " far points";
  EXPECT_LE(d.hausdorff_mm, r.tolerance);
  EXPECT_NEAR(d.hausdorff_mm, r.hausdorff_mm, 1e-12);
}

TEST(Remeshing, WhenEveryAttemptFailsTheMeshIsKeptAsGiven) {
  // One attempt only: the crossings of the first remeshing cannot be mended, so the input
  // comes back unchanged, counted.
  field::FieldOptions o;
  const TriangleMesh before = unremeshed(part("twist_fins"), o);
  field::RemeshOptions ro = o.remesh_options;
  ro.max_attempts = 1;
  field::RemeshReport r;
  const TriangleMesh out = field::remeshed(before, ro, false, r);
  EXPECT_TRUE(r.kept_input);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_GT(r.first_crossing_pairs, 0u);
  EXPECT_EQ(r.faces_remeshed, 0u);
  EXPECT_EQ(r.faces_after, r.faces_before);
  EXPECT_EQ(out.V, before.V);
  EXPECT_EQ(out.F, before.F);
}

TEST(Remeshing, AFineToleranceKeepsMoreAsGivenButStaysWithinIt) {
  // The thin cup at a 3 mm edge: its 1 mm wall's chords deviate; at 0.05 mm more of it is
  // kept than at the default, and what comes out honours each tolerance.
  field::FieldOptions o;
  o.remesh = field::RemeshMode::Always;
  o.remesh_options.target_edge = 3.0;
  const TriangleMesh input = part("thin_wall");
  const TriangleMesh before = unremeshed(input, o);
  const auto coarse = field::compute_field(input, o, "thin_wall");
  o.remesh_options.tolerance = 0.05;
  const auto fine = field::compute_field(input, o, "thin_wall");
  EXPECT_GE(fine.remesh.faces_kept, coarse.remesh.faces_kept);
  EXPECT_NEAR(coarse.remesh.tolerance, 0.9, 1e-12);  // 0.3 x the 3 mm edge
  EXPECT_EQ(fine.remesh.tolerance, 0.05);
  for (const auto* f : {&coarse, &fine}) {
    const auto d = field::check_remeshed(before, f->mesh, f->remesh.tolerance);
    EXPECT_TRUE(d.ok()) << d.crossing_pairs << " crossings, " << d.far_points << " far points";
  }
}

// The property: a part valid as given is never refused because of remeshing, whatever the
// edge and mode, whole or cut through a thin feature; what comes out is a valid solid within
// the tolerance of what went in.
struct HardPart {
  const char* name;
  std::optional<double> cut_z;
};

class RemeshingNeverBreaks : public ::testing::TestWithParam<std::tuple<HardPart, double, field::RemeshMode>> {};

TEST_P(RemeshingNeverBreaks, AValidPart) {
  const auto& [hard, edge, mode] = GetParam();
  field::FieldOptions o;
  o.cut_base_z = hard.cut_z;
  o.remesh = mode;
  o.remesh_options.target_edge = edge;
  const TriangleMesh input = part(hard.name);
  const TriangleMesh before = unremeshed(input, o);
  field::FieldResult f;
  ASSERT_NO_THROW(f = field::compute_field(input, o, hard.name));
  EXPECT_NO_THROW(check_solid(f.mesh, hard.name));
  const auto d = field::check_remeshed(before, f.mesh, f.remesh.tolerance);
  EXPECT_TRUE(d.ok()) << d.crossing_pairs << " crossings, " << d.far_points << " far points, hausdorff "
                      << d.hausdorff_mm;
  EXPECT_TRUE(f.delta.allFinite());
}

INSTANTIATE_TEST_SUITE_P(
    HardParts, RemeshingNeverBreaks,
    ::testing::Combine(::testing::Values(HardPart{"twist_fins", std::nullopt}, HardPart{"twist_fins", 1.3},
                                         HardPart{"thin_wall", std::nullopt}, HardPart{"fin", std::nullopt},
                                         HardPart{"slot", std::nullopt}, HardPart{"tilted_tube", -10.0}),
                       ::testing::Values(1.0, 3.0), ::testing::Values(field::RemeshMode::Auto, field::RemeshMode::Always)),
    [](const auto& info) {
      const HardPart& p = std::get<0>(info.param);
      std::string n = std::string(p.name) + (p.cut_z ? "_cut" : "") + "_edge" +
                      std::to_string(static_cast<int>(std::get<1>(info.param))) +
                      (std::get<2>(info.param) == field::RemeshMode::Auto ? "_auto" : "_always");
      return n;
    });
