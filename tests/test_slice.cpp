// The slice stage: Curved_Layer_Decomposition (Section 2.3) with Eq. 11 rectification.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "csg.h"
#include "error.h"
#include "clip_to_solid.h"
#include "decomposition.h"
#include "field.h"
#include "mesh_io.h"
#include "shapes.h"

using namespace isolayer;

namespace {

field::FieldResult field_of(const TriangleMesh& m) {
  field::FieldOptions o;
  o.remesh = field::RemeshMode::Never;
  return field::compute_field(m, o, "test");
}

slice::DecompositionOptions options(double tau_min) {
  slice::DecompositionOptions o;
  o.method = slice::LayerMethod::Surface;  // the paper's layers, which these tests are about
  o.choice.target_thickness = 0.5;
  o.tau_min = tau_min;
  o.tau_max = 1.0;
  o.grid.voxel_size = 0.3;
  o.grid.band = 2.0;
  return o;
}

// The demo part (data/demo/mushroom.stl) with the default field.
field::FieldResult demo_field() {
  const LoadedMesh demo = read_solid(std::filesystem::path(ISOLAYER_SOURCE_DIR) / "data/demo/mushroom.stl");
  return field::compute_field(demo.mesh, field::FieldOptions{}, "demo");
}

}  // namespace

TEST(Slice, CylinderLayersAreFlatAndHalfAMillimetreApart) {
  const auto f = field_of(test::cylinder(8, 10, 64, 20));
  const harmonic::SolidClipper solid(f.mesh);
  const auto d = slice::decompose(f, solid, options(0.3));
  ASSERT_GE(d.levels.size(), 18u);
  EXPECT_EQ(d.intersections, 0u);
  for (std::size_t k = 0; k < d.patches.size(); ++k) {
    const auto& p = d.patches[k];
    if (p.delta >= 10) continue;  // past the rim the levels run across the top
    EXPECT_LT(p.mesh.V.col(2).maxCoeff() - p.mesh.V.col(2).minCoeff(), 1e-7) << "flat";
    EXPECT_EQ(d.levels[static_cast<std::size_t>(p.order)].rectifications, 0);
    // Thickness (the exact distance to the layer below) is τ0 = 0.5 everywhere, to the heat
    // method's accuracy on δ*.
    EXPECT_NEAR(p.thickness.minCoeff(), 0.5, 1e-3);
    EXPECT_NEAR(p.thickness.maxCoeff(), 0.5, 1e-3);
    for (int n : p.passes) EXPECT_EQ(n, 1);
  }
}

TEST(Slice, ThinLayersAreRectifiedByEquation11) {
  // τ_l above τ0 forces Eq. 11 on every level: Δδ' = Δδ · τ_l / τ_min = 0.5 · 0.6 / 0.5.
  const auto f = field_of(test::cylinder(8, 10, 64, 20));
  const harmonic::SolidClipper solid(f.mesh);
  const auto d = slice::decompose(f, solid, options(0.6));
  int rectified = 0;
  for (const auto& p : d.patches) {
    if (p.delta >= 10) continue;
    EXPECT_GE(p.thickness.minCoeff(), 0.6 - 1e-3);
    rectified += d.levels[static_cast<std::size_t>(p.order)].rectifications;
  }
  EXPECT_GE(rectified, 10);
  for (const auto& l : d.levels)
    if (l.delta < 10) EXPECT_NEAR(l.interval, 0.6, 1e-3);
}

TEST(Slice, ThicknessBeyondTauMaxAsksForSubLayerPasses) {
  // With τ_u below τ0 every layer needs two passes (Fig. 18).
  const auto f = field_of(test::cylinder(8, 6, 48, 12));
  const harmonic::SolidClipper solid(f.mesh);
  auto o = options(0.3);
  o.tau_max = 0.3;
  const auto d = slice::decompose(f, solid, o);
  for (const auto& p : d.patches)
    if (p.delta < 6)
      for (int n : p.passes) EXPECT_EQ(n, 2);
}

// Fig. 11: under the demo mushroom's cap the field has a local maximum, and the first build
// of a level there dips into the printed material (a negative distance). Eq. 11 rectifies it
// like a too-thin layer: no final layer intersects and every layer is at least τ_l thick.
TEST(Slice, LayerDippingIntoPrintedMaterialIsRectified) {
  const auto f = demo_field();
  const harmonic::SolidClipper solid(f.mesh);
  auto o = options(0.3);
  o.fill.target_edge = 1.0;
  const auto d = slice::decompose(f, solid, o);
  int intersected = 0;
  for (const auto& l : d.levels)
    if (l.intersected) {
      ++intersected;
      EXPECT_GE(l.rectifications, 1);
      EXPECT_GE(l.min_thickness, 0.3 - 1e-9);
    }
  EXPECT_GE(intersected, 1) << "the first build of some level should dip into printed material";
  EXPECT_EQ(d.intersections, 0u);
  for (const auto& p : d.patches) EXPECT_GE(p.thickness.minCoeff(), 0.0);
}

// The two ways of answering thickness queries (the OpenVDB grid's closest-triangle indices
// with the trees beyond its band, or the per-surface trees alone) are both exact and go
// through the same point-triangle arithmetic, so the whole decomposition must come out the
// same to the last bit, rectifications, trimmed layers and all (the mushroom has both).
TEST(Slice, GridAndTreesGiveTheSameDecomposition) {
  const auto f = demo_field();
  const harmonic::SolidClipper solid(f.mesh);
  auto with_grid = options(0.3), trees_only = options(0.3);
  with_grid.grid.use_grid = true;
  trees_only.grid.use_grid = false;
  const auto a = slice::decompose(f, solid, with_grid), b = slice::decompose(f, solid, trees_only);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  ASSERT_EQ(a.patches.size(), b.patches.size());
  int rectified = 0;
  for (std::size_t i = 0; i < a.levels.size(); ++i) {
    EXPECT_EQ(a.levels[i].delta, b.levels[i].delta);
    EXPECT_EQ(a.levels[i].rectifications, b.levels[i].rectifications);
    rectified += a.levels[i].rectifications;
  }
  EXPECT_GE(rectified, 1);
  for (std::size_t k = 0; k < a.patches.size(); ++k) {
    EXPECT_EQ(a.patches[k].mesh.V, b.patches[k].mesh.V);
    EXPECT_EQ(a.patches[k].thickness, b.patches[k].thickness);
    EXPECT_EQ(a.patches[k].support, b.patches[k].support);
  }
  EXPECT_EQ(a.trimmed_faces, b.trimmed_faces);
}

namespace {
// The CAD part with a large flat base: a wide block, 4 mm high, with a boss standing on it
// off centre (16 mm high in all). The field runs across the block's top face, where levels
// lie on the face itself and print nothing, before it climbs the boss.
field::FieldResult block_with_boss() {
  TriangleMesh boss = test::cylinder(4, 16, 48, 16);
  boss.V.col(0).array() += 8;
  return field::compute_field(test::mesh_union(test::box(-20, -14, 0, 20, 14, 4), boss), field::FieldOptions{}, "block");
}
}  // namespace

// On that part Eq. 11 used to step from a near-zero minimum four times over and again: the
// first layers of the boss were 17-19 mm thick, jumping from the block's top to near the
// boss's. The bracketed search keeps every level's bulk below τ_u; the decomposition reaches
// the top of the part (nothing of it farther than τ_u from a layer, else it would throw).
TEST(Slice, FlatWideBaseIsDecomposedToTheTopWithoutHugeLayers) {
  const auto f = block_with_boss();
  const harmonic::SolidClipper solid(f.mesh);
  auto o = options(0.3);
  o.fill.target_edge = 1.0;
  const auto d = slice::decompose(f, solid, o);
  double top = 0;
  std::vector<double> t;
  for (const auto& p : d.patches) {
    top = std::max(top, p.mesh.V.col(2).maxCoeff());
    t.insert(t.end(), p.thickness.data(), p.thickness.data() + p.thickness.size());
  }
  EXPECT_GT(top, 16 - o.tau_max);
  std::sort(t.begin(), t.end());
  EXPECT_LT(t[t.size() * 99 / 100], 2.0) << "p99 thickness";
  EXPECT_LT(t.back(), 6.0) << "the boss's first layers";
  std::cout << d.levels.size() << " layers, thickness p99 " << t[t.size() * 99 / 100] << ", max " << t.back() << " mm\n";
}

// Trimming beyond slice.max_trimmed_share is an error naming the level and the patch, not a
// count: under the demo mushroom's cap the first build of a level dips into printed material
// (Fig. 11); with no Eq. 11 rebuild to rectify it and no share allowed, the decomposition
// stops there.
TEST(Slice, TrimmingMoreThanTheShareIsAnErrorNamingTheLevel) {
  const auto f = demo_field();
  const harmonic::SolidClipper solid(f.mesh);
  auto o = options(0.3);
  o.fill.target_edge = 1.0;
  o.max_rectifications = 0;
  o.max_trimmed_share = 0;
  o.tau_max = 0.35;  // dips deeper than this count: with no rebuilds the demo's cap layer dips more
  try {
    slice::decompose(f, solid, o);
    FAIL() << "no layer was trimmed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("level δ = "), std::string::npos) << m;
    EXPECT_NE(m.find("patch "), std::string::npos) << m;
    EXPECT_NE(m.find("slice.max_trimmed_share"), std::string::npos) << m;
  }
}

// The paper's claim on its kinds of part, multi-branch and genus one (Fig. 27; our own
// tests/data/parts/branches and standing_ring): curved layers keep HT below the threshold far
// more often than planar layers with as many layers, with no intersecting layers.
class SliceOnModels : public ::testing::TestWithParam<const char*> {};
TEST_P(SliceOnModels, CurvedLayersBeatPlanarOnHt) {
  const auto out = test::temp_dir("slice") / "out";
  // The claim is about the layers: the plan's verdicts (verify's, and the path's head clearance)
  // are accepted whatever they are.
  const auto r = test::run_program("isolayer", {"run", test::model(GetParam()).string(), "-o", out.string(), "-q",
                                                "--set", "verify.accept=true", "--set", "machine.accept_collisions=true"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(test::read_text(out / "report.json"));
  EXPECT_EQ(report["layers"]["intersections"], 0);
  const double curved = report["ht"]["curved"]["fraction_above"], planar = report["ht"]["planar"]["fraction_above"];
  std::cout << GetParam() << ": " << report["layers"]["count"] << " layers, HT > 1.5 on " << 100 * curved
            << " % of boundary points (planar " << 100 * planar << " %), p99 " << report["ht"]["curved"]["p99"]
            << " (planar " << report["ht"]["planar"]["p99"] << ")\n";
  EXPECT_LT(curved, 0.5 * planar);
}
INSTANTIATE_TEST_SUITE_P(Models, SliceOnModels, ::testing::Values("branches.stl", "standing_ring.stl"), [](const auto& info) {
  std::string n = info.param;
  return n.substr(0, n.find('.'));
});
