// The verifier on synthetic plans with known answers: a perfect cylinder plan passes; a plan
// missing a layer, with a bead in the air, with a bead outside the part, or driving the nozzle
// cone into the plate or into printed material fails, naming the place; the voxel kernels
// (interior by columns, the min-pyramid's cone queries) against brute force; the planar
// baseline on a shape whose overhang is known.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "hash.h"
#include "post/gstar_code.h"
#include "shapes.h"
#include "solid_columns.h"
#include "verify.h"
#include "verify_io.h"
#include "voxel_grid.h"

using namespace isolayer;
using namespace isolayer::verify;
using post::Move;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kWidth = 1.0, kLayer = 0.5, kFilament = 1.75;

// Builds G*-code moves: layer marks, travels and print moves with E by Eq. 12.
struct PlanBuilder {
  std::vector<Move> moves;
  double e = 0;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  int blocks = 0;

  void layer(double delta) {
    Move m;
    m.kind = Move::Kind::Layer;
    m.layer.order = blocks++;
    m.layer.delta = delta;
    m.layer.patch = m.layer.order;
    m.line = moves.size() + 1;
    moves.push_back(m);
  }
  void travel(const Eigen::Vector3d& p, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
    Move m;
    m.kind = Move::Kind::Travel;
    m.tip = p, m.axis = axis.normalized(), m.line = moves.size() + 1;
    moves.push_back(m);
    at = p;
  }
  // A print move to p depositing a bead of thickness `tau` (Eq. 12).
  void print(const Eigen::Vector3d& p, double tau, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
    const double length = (p - at).norm();
    e += kWidth * tau * length / (kPi * 0.25 * kFilament * kFilament);
    Move m;
    m.kind = Move::Kind::Print;
    m.tip = p, m.axis = axis.normalized(), m.e = e, m.feed = 1200, m.line = moves.size() + 1;
    moves.push_back(m);
    at = p;
  }
  // Concentric rings filling a disk of radius `radius` about (cx, cy) at tip height z.
  void disk(double radius, double z, double tau, double cx = 0, double cy = 0,
            const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(), double hole = 0) {
    for (double r = radius - 0.5 * kWidth; r > hole; r -= kWidth) {
      const int n = std::max(6, static_cast<int>(std::ceil(2 * kPi * r / 0.4)));
      travel({cx + r, cy, z}, axis);
      for (int i = 1; i <= n; ++i) print({cx + r * std::cos(2 * kPi * i / n), cy + r * std::sin(2 * kPi * i / n), z}, tau, axis);
    }
  }
};

// Planar layers of rings filling a solid of revolution with radius(z) at each layer's middle.
PlanBuilder revolution_plan(const std::function<double(double)>& radius, double height, int skip_layer = -1) {
  PlanBuilder b;
  const int layers = static_cast<int>(std::round(height / kLayer));
  for (int k = 0; k < layers; ++k) {
    if (k == skip_layer) continue;
    b.layer((k + 1) * kLayer);
    b.disk(radius((k + 0.5) * kLayer), (k + 1) * kLayer, kLayer);
  }
  return b;
}

VerifyOptions options() {
  VerifyOptions o;
  o.sampling.bead_width = kWidth;
  o.sampling.filament_diameter = kFilament;
  o.planar_layer = kLayer;
  return o;
}

}  // namespace

TEST(Verify, PerfectCylinderPlanPasses) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  const PlanBuilder plan = revolution_plan([](double) { return 10.0; }, 10);
  const VerifyResult r = verify_plan(plan.moves, part, options());
  EXPECT_NEAR(r.volume_ratio, 1.0, 0.01);
  EXPECT_GE(r.coverage, 0.99);
  EXPECT_EQ(r.outside_samples, 0u);
  EXPECT_EQ(r.unsupported_area, 0.0);
  EXPECT_EQ(r.material_collisions + r.plate_collisions, 0u);
  EXPECT_NEAR(r.planar_unsupported_area, 0.0, 1e-9);  // a cylinder needs no support when sliced flat
  EXPECT_TRUE(r.passed()) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_NEAR(r.part_volume, kPi * 100 * 10, 0.01 * kPi * 1000);
}

TEST(Verify, MissingTopHalfIsUncovered) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  const PlanBuilder plan = revolution_plan([](double) { return 10.0; }, 5);
  const VerifyResult r = verify_plan(plan.moves, part, options());
  EXPECT_NEAR(r.volume_ratio, 0.5, 0.01);
  EXPECT_NEAR(r.coverage, 0.5, 0.03);
  ASSERT_FALSE(r.uncovered.empty());
  EXPECT_NEAR(r.uncovered.front().volume, kPi * 100 * 5, 0.1 * kPi * 500);  // less the voxels within reach of the top layer
  EXPECT_NEAR(r.uncovered.front().centre.z(), 7.5, 0.2);
  ASSERT_EQ(r.failures.size(), 2u);  // volume and coverage: what is printed is sound
}

TEST(Verify, MissingLayerFailsWithTheLayerAboveNamed) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  const PlanBuilder plan = revolution_plan([](double) { return 10.0; }, 10, 8);
  const VerifyResult r = verify_plan(plan.moves, part, options());
  EXPECT_NEAR(r.volume_ratio, 19.0 / 20, 0.01);
  // The layer above the gap has nothing within reach below it: its whole footprint is unsupported.
  EXPECT_NEAR(r.unsupported_area, kPi * 100, 0.05 * kPi * 100);
  ASSERT_FALSE(r.passed());
  // Blocks are numbered by the ;LAYER: value: the ninth layer (k = 8) is missing, the next one
  // (block order 8, the tenth layer) is the one without support.
  bool named = false;
  for (const auto& f : r.failures) named = named || (f.find("unsupported") != std::string::npos && f.find("layer 8 ") != std::string::npos);
  EXPECT_TRUE(named) << r.failures.back();
}

// A hole in one layer is within the coverage's reach of the layers about it (coverage stays
// near 100 %), but the layer above has nothing below it across the hole: the support test finds
// it (the bunny's holed volume layers were found so), with the layer above named.
TEST(Verify, HoleInOneLayerIsFoundByTheSupportOfTheLayerAbove) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  PlanBuilder b;
  for (int k = 0; k < 20; ++k) {
    b.layer((k + 1) * kLayer);
    b.disk(10, (k + 1) * kLayer, kLayer, 0, 0, Eigen::Vector3d::UnitZ(), k == 8 ? 3.0 : 0.0);  // layer 8: rings r >= 3.5 only
  }
  const VerifyResult r = verify_plan(b.moves, part, options());
  EXPECT_GE(r.coverage, 0.97);  // invisible to coverage
  // Layer 9's beads over the hole (r < 3) are held only where Eq. 1's cone reaches the hole's
  // edge: HT·τ = 0.75 mm out from the edge at 48.2°, i.e. 0.56 mm in, so about π (3 - 0.56)².
  EXPECT_NEAR(r.unsupported_area, kPi * std::pow(3 - 0.56, 2), 0.25 * kPi * std::pow(3 - 0.56, 2));
  ASSERT_FALSE(r.passed());
  bool named = false;
  for (const auto& f : r.failures) named = named || (f.find("unsupported") != std::string::npos && f.find("layer 9 ") != std::string::npos);
  EXPECT_TRUE(named) << r.failures.back();
}

TEST(Verify, BeadInTheAirIsUnsupportedAndOutside) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  PlanBuilder plan = revolution_plan([](double) { return 10.0; }, 10);
  plan.layer(20);
  plan.travel({-5, 0, 15});
  plan.print({5, 0, 15}, kLayer);  // 10 mm of bead 5 mm above the top
  const VerifyResult r = verify_plan(plan.moves, part, options());
  EXPECT_NEAR(r.unsupported_area, 10 * kWidth, 0.5);
  EXPECT_EQ(r.outside_samples, 20u);  // 10 mm at 0.5 mm samples
  EXPECT_FALSE(r.passed());
}

TEST(Verify, BeadOutsideThePartIsCounted) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  PlanBuilder plan = revolution_plan([](double) { return 10.0; }, 10);
  plan.layer(30);
  plan.travel({0, 0, 25});  // up and over, then down beside the part, beyond the head cone's reach
  plan.travel({17, -5, 25});
  plan.travel({17, -5, kLayer});
  plan.print({17, 5, kLayer}, kLayer);  // on the plate, 7 mm beside the part
  VerifyOptions o = options();
  o.thresholds.max_outside = 0.001;  // 20 samples of about 12 600 is 0.16 %
  const VerifyResult r = verify_plan(plan.moves, part, o);
  EXPECT_EQ(r.outside_samples, 20u);
  EXPECT_EQ(r.unsupported_area, 0.0);  // the plate holds it
  EXPECT_NEAR(r.fraction_outside, 20.0 / double(r.samples), 1e-12);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures.front().find("outside"), std::string::npos) << r.failures.front();
}

namespace {
// One layer of a cylinder, then the first layer again with the axis 75° from vertical: the 30°
// cone dips under z = 0.
PlanBuilder tilted_under_the_plate() {
  PlanBuilder plan = revolution_plan([](double) { return 10.0; }, 0.5);
  const Eigen::Vector3d tilted(std::sin(75 * kPi / 180), 0, std::cos(75 * kPi / 180));
  plan.layer(0.5);
  plan.travel({0, -3, kLayer}, tilted);
  plan.print({0, 3, kLayer}, 0.01, tilted);
  return plan;
}
}  // namespace

TEST(Verify, TiltedConeUnderThePlateIsACollision) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  const PlanBuilder plan = tilted_under_the_plate();
  const VerifyResult r = verify_plan(plan.moves, part, options());
  EXPECT_GT(r.plate_collisions, 0u);
  EXPECT_FALSE(r.passed());
}

// The viewer's script (print.verify.js) of a plan with a known collision, the tilted cone
// under the plate: it names the G*-code text by its hash and carries every colliding move with
// its line (the tilted print move's), the plate as what it hits and the place, on the plate.
TEST(Verify, TheViewersScriptCarriesTheCollisionsOfTheGcodeItJudged) {
  const TriangleMesh part = test::cylinder(10, 10, 256, 4);
  const PlanBuilder plan = tilted_under_the_plate();
  // Through the text, as the stage reads it: lines are the file's.
  post::GStarSetup setup;
  setup.header = {"test"};
  const std::string text = post::write_gstar(plan.moves, setup);
  const std::vector<Move> moves = post::parse_gstar(text, "print.gcode");
  std::set<std::size_t> tilted_lines;  // the travel onto the tilted stroke and its print move
  for (const Move& m : moves)
    if (m.axis.z() < 0.5 && m.kind != Move::Kind::Layer) tilted_lines.insert(m.line);
  ASSERT_EQ(tilted_lines.size(), 2u);
  const VerifyResult r = verify_plan(moves, part, options());
  ASSERT_GT(r.plate_collisions, 0u);
  const std::string script = viewer_script(r, text);
  const std::string head = "window.ISOLAYER_VERIFY = ";
  const auto from = script.find(head);
  ASSERT_NE(from, std::string::npos);
  const auto end = script.rfind(';');
  const nlohmann::json v = nlohmann::json::parse(script.substr(from + head.size(), end - from - head.size()));
  EXPECT_EQ(v["gcode_hash"], hex64(hash_text(text)));
  EXPECT_FALSE(v["passed"].get<bool>());
  EXPECT_EQ(v["failures"].size(), r.failures.size());
  const auto& c = v["collisions"];
  ASSERT_EQ(c["line"].size(), r.material_collisions + r.plate_collisions);
  bool print_hit = false;
  for (std::size_t i = 0; i < c["line"].size(); ++i) {
    EXPECT_EQ(tilted_lines.count(c["line"][i].get<std::size_t>()), 1u) << "line " << c["line"][i];
    EXPECT_EQ(c["hit_block"][i], -1) << "the plate";
    EXPECT_LE(c["point"][i][2].get<double>(), kLayer + 1e-9);
    print_hit |= c["print"][i] == 1;
  }
  EXPECT_TRUE(print_hit) << "the tilted print move collides";
}

// The collision issue's analytic case: a column printed first, then a ring beside it printed
// with the axis leaning towards the column (the cone reaches it) or vertical (clear).
TEST(Verify, LeaningAxisBesideAColumnHitsAndVerticalIsClear) {
  // The ring's strokes 7.5 mm and more from the column: beyond the vertical cone's 6.3 mm reach.
  const TriangleMesh part = test::combined(test::cylinder(2, 10, 64, 4), test::box(9, -3, 0, 13, 3, 0.5));
  for (const bool lean : {true, false}) {
    PlanBuilder plan;
    for (int k = 0; k < 20; ++k) {
      plan.layer((k + 1) * kLayer);
      plan.disk(2, (k + 1) * kLayer, kLayer);
    }
    const Eigen::Vector3d axis = lean ? Eigen::Vector3d(-1, 0, 1) : Eigen::Vector3d::UnitZ();  // 45° towards the column
    plan.layer(100);
    plan.travel({0, 0, 25});  // up from the column's top first
    for (double x = 9.5; x < 13; x += 1) {
      plan.travel({x, -2.5, kLayer}, axis);
      plan.print({x, 2.5, kLayer}, kLayer, axis);
    }
    VerifyOptions o = options();
    const VerifyResult r = verify_plan(plan.moves, part, o);
    if (lean)
      EXPECT_GT(r.material_collisions, 0u);
    else
      EXPECT_EQ(r.material_collisions, 0u);
  }
}

namespace {
// The axis tilted by `deg` from +Z towards +X (negative: towards -X).
Eigen::Vector3d leaning(double deg) { return {std::sin(deg * kPi / 180), 0, std::cos(deg * kPi / 180)}; }

VerifyOptions cone_only() {
  VerifyOptions o = options();
  o.head.block.reset();
  o.head.carriage.reset();
  return o;
}
}  // namespace

// A travel over a ridge (x in [-1, 1], 5 mm high) at 9 mm, the axis leaning 60° along the
// travel: the tip passes 4 mm over the ridge and the cone's lowest side (9.75 cos 60° -
// 5.84 sin 60° = -0.18 mm below the tip) too, but the swept heater block's bottom rim (10.25 mm
// up the axis, radius 14.98 mm) is 7.85 mm below the tip, 16.4 mm ahead of it: over the ridge
// while the tip is 12.6 to 17.4 mm before it, where the block's bottom cap is in the ridge.
TEST(Verify, TravelOverARidgeClearsTheTipAndTheConeNotTheHeaterBlock) {
  const TriangleMesh part = test::box(-1, -10, 0, 1, 10, 5);
  PlanBuilder plan;
  for (int k = 0; k < 10; ++k) {
    plan.layer((k + 1) * kLayer);
    for (const double x : {-0.5, 0.5}) {
      plan.travel({x, -9.5, (k + 1) * kLayer});
      plan.print({x, 9.5, (k + 1) * kLayer}, kLayer);
    }
  }
  plan.layer(100);
  plan.travel({0.5, 9.5, 30});
  plan.travel({-25, 0, 30});
  plan.travel({-25, 0, 30}, leaning(60));  // the table tilts in place
  plan.travel({-25, 0, 9}, leaning(60));
  plan.travel({10, 0, 9}, leaning(60));    // the leg over the ridge
  const VerifyResult whole = verify_plan(plan.moves, part, options());
  EXPECT_EQ(whole.material_collisions, 1u);
  EXPECT_EQ(whole.plate_collisions, 0u);
  ASSERT_EQ(whole.collisions.at.size(), 1u);
  EXPECT_LE(std::abs(whole.collisions.at.front().x()), 1.0) << "in the ridge";
  EXPECT_FALSE(whole.passed());
  const VerifyResult cone = verify_plan(plan.moves, part, cone_only());
  EXPECT_EQ(cone.material_collisions + cone.plate_collisions, 0u);
  EXPECT_GT(whole.head_poses, whole.head_moves) << "long legs are checked at several poses";
}

// Material of the block being printed counts once the nozzle has left it: line A, then in the
// same block line B 3 mm beside it, the axis leaning 65° towards A: the cone's lower side
// (s cos 65° - (0.21 + 0.58 s) sin 65° below the tip) is 0.44 mm under the tip over A, in A's
// bead. Leaning away the same cone is clear: B's own bead under the tip is the one being laid.
TEST(Verify, StrokesOfTheCurrentBlockAlreadyPrintedCountTheBeadBeingLaidDoesNot) {
  const TriangleMesh part = test::box(-0.5, -5, 0, 3.5, 5, 3.5);
  for (const double lean : {-65.0, 65.0}) {
    SCOPED_TRACE(lean);
    PlanBuilder plan;
    const double z = 3.5;
    plan.layer(z);
    plan.travel({0, -5, z});
    plan.print({0, 5, z}, kLayer);
    plan.travel({0, 5, 20});
    plan.travel({3, -5, 20}, leaning(lean));
    plan.travel({3, -5, z}, leaning(lean));
    plan.print({3, 5, z}, kLayer, leaning(lean));
    const VerifyResult r = verify_plan(plan.moves, part, cone_only());
    EXPECT_EQ(r.plate_collisions, 0u);
    if (lean < 0) {
      EXPECT_GT(r.material_collisions, 0u);
      EXPECT_LE(std::abs(r.collisions.at.front().x()), 0.5) << "in line A";
    } else {
      EXPECT_EQ(r.material_collisions, 0u);
    }
  }
}

// A travel leg straight through a printed post whose two end poses are clear: the sweep finds it.
TEST(Verify, SweepFindsATravelThroughAPostWhoseEndsAreClear) {
  const TriangleMesh part = test::cylinder(2, 10, 64, 4);
  PlanBuilder plan;
  for (int k = 0; k < 20; ++k) {
    plan.layer((k + 1) * kLayer);
    plan.disk(2, (k + 1) * kLayer, kLayer);
  }
  plan.layer(100);
  plan.travel({0, 0, 40});
  plan.travel({-20, 0, 40});
  plan.travel({-20, 0, 5});  // beside the post, clear of it
  plan.travel({20, 0, 5});   // through it
  const VerifyResult r = verify_plan(plan.moves, part, cone_only());
  EXPECT_EQ(r.material_collisions, 1u);
  EXPECT_LE(std::abs(r.collisions.at.front().x()), 2.0);
}

TEST(SolidColumns, CylinderInteriorIsInsideTheRadius) {
  const TriangleMesh part = test::cylinder(5, 4, 512, 2);
  const GridFrame f = frame_around({-6, -6, -1}, {6, 6, 5}, 0.25, 0, 1u << 24);
  const SolidColumns columns(part, f);
  const auto inside = columns.interior();
  std::size_t wrong = 0;
  for (int k = 0; k < f.dims[2]; ++k)
    for (int j = 0; j < f.dims[1]; ++j)
      for (int i = 0; i < f.dims[0]; ++i) {
        const Eigen::Vector3d c = f.centre(i, j, k);
        const double r = std::hypot(c.x(), c.y());
        if (std::abs(r - 5) < 0.01 || std::abs(c.z()) < 1e-9 || std::abs(c.z() - 4) < 1e-9) continue;
        const bool expected = r < 5 && c.z() > 0 && c.z() < 4;
        wrong += inside[f.index(i, j, k)] != expected;
      }
  EXPECT_EQ(wrong, 0u);
}

TEST(MinPyramid, ConeQueriesMatchBruteForce) {
  GridFrame f;
  f.voxel = 0.5;
  f.dims = {23, 17, 29};
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 2000);
  std::vector<std::int32_t> values(f.size(), MinPyramid::kEmpty);
  for (auto& v : values)
    if (value(rng) < 100) v = value(rng);
  const MinPyramid pyramid(f, values);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int q = 0; q < 300; ++q) {
    Cone c;
    c.apex = Eigen::Vector3d(5.5 + 5 * u(rng), 4 + 4 * u(rng), 7 + 7 * u(rng));
    c.axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    c.r0 = 0.5 * (1 + u(rng));
    c.set_half_angle_tangent(0.6 * (1 + u(rng)));
    c.length = 3 * (1 + u(rng));
    const std::int32_t limit = value(rng);
    bool brute = false;
    for (int k = 0; k < f.dims[2] && !brute; ++k)
      for (int j = 0; j < f.dims[1] && !brute; ++j)
        for (int i = 0; i < f.dims[0] && !brute; ++i)
          brute = values[f.index(i, j, k)] < limit && c.contains(f.centre(i, j, k));
    EXPECT_EQ(pyramid.any_below(c, limit), brute) << "query " << q;
  }
}

// A stem of radius 5 under a cap of radius 10: sliced flat, the cap's underside is unsupported
// but for the ring the support cone reaches from the stem.
TEST(Verify, PlanarBaselineFindsTheCapsUnderside) {
  const TriangleMesh part = test::revolve({{0, 0}, {5, 0}, {5, 10}, {10, 10}, {10, 12}, {0, 12}}, 256);
  std::size_t layers = 0;
  const SupportCone support{1.5, 0.05};
  const double area = planar_unsupported_area(part, 0.1, kLayer, support, layers);
  // The support region from the cap's first layer's top reaches the stem's top within this
  // (Eq. 1's overhang τ·tan(acos(1 / HT)), the tolerance included: its radius times the
  // half-angle's sine); the 0.1 mm column cells blur the stem's rim by at most 0.05 mm, about
  // 2.5 % of the ring's area.
  const double reach = (1.5 * kLayer + support.tolerance) * std::sqrt(1 - 1 / 2.25);
  const double expected = kPi * (100 - (5 + reach) * (5 + reach));
  EXPECT_EQ(layers, 24u);
  EXPECT_NEAR(area, expected, 0.03 * expected);
}
