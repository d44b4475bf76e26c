// The G*-code of Section 3 (stages/post/gstar_code.h): the rotation vector, a layer written and
// parsed back, the thin-wall ;WIDTH: line, a ;LAYER: line opening every patch and pass, and bad
// lines named by file and line.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "error.h"
#include "gstar_code.h"
#include "post_fixtures.h"
#include "travel.h"

using namespace isolayer;
using namespace isolayer::post;
using namespace isolayer::test;
using Vec3 = Eigen::Vector3d;

TEST(GStar, RotationVectorTakesZOntoTheAxis) {
  EXPECT_EQ(rotation_vector(Vec3::UnitZ()), Vec3::Zero());
  EXPECT_TRUE(rotation_vector(Vec3::UnitX()).isApprox(Vec3(0, kPi / 2, 0)));
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  for (int i = 0; i < 200; ++i) {
    const Vec3 a = Vec3(n(rng), n(rng), n(rng)).normalized();
    EXPECT_LT(angle_between(axis_of_rotation_vector(rotation_vector(a)), a), 1e-12);
  }
  EXPECT_LT(angle_between(axis_of_rotation_vector(rotation_vector(-Vec3::UnitZ())), -Vec3::UnitZ()), 1e-12);
}

TEST(GStar, OneLayerDiskParsedBackEqualsTheToolpath) {
  path::Toolpath tp;
  tp.passes.push_back(disk_pass(8, 0.5, 2 * kDeg));
  tp.passes[0].patch = 0;
  const TravelOptions o;
  const MovePlan plan = plan_moves(tp, {rectangle(-9, 9, -9, 9, 0.5)}, o);
  GStarSetup setup;
  setup.header = {"process.nozzle_mm = 1"};
  const std::string text = write_gstar(plan.moves, setup);
  EXPECT_EQ(text, write_gstar(plan.moves, setup)) << "deterministic";
  EXPECT_TRUE(text.starts_with("; isolayer G*-code 1\n; units: mm; rotation vector in radians; E absolute filament length in mm\nM82\n"));
  EXPECT_NE(text.find("; process.nozzle_mm = 1\n"), std::string::npos);
  EXPECT_NE(text.find("\n;LAYER:0 DELTA:0.5000 PATCH:0 PASS:1/1\n"), std::string::npos);
  EXPECT_NE(text.find("M109 S210"), std::string::npos);

  const std::vector<Move> moves = parse_gstar(text, "print.gcode");
  ASSERT_EQ(moves.size(), plan.moves.size());
  // The print moves, stroke by stroke, are the toolpath's points after the first, with E
  // growing by the points' ΔE (retractions in between give back what they take).
  std::size_t k = 0;
  double e = 0;
  int layers = 0;
  for (const auto& s : tp.passes[0].strokes) {
    while (moves[k].kind != Move::Kind::Print) {
      layers += moves[k].kind == Move::Kind::Layer;
      if (moves[k].kind == Move::Kind::Travel && moves[k + 1].kind == Move::Kind::Retract) {
        // The travel's last pose is the stroke's first point.
        EXPECT_LT((moves[k].tip - s.positions[0]).norm(), 1e-4);
      }
      ++k;
    }
    for (std::size_t i = 1; i < s.size(); ++i, ++k) {
      ASSERT_EQ(moves[k].kind, Move::Kind::Print);
      EXPECT_LT((moves[k].tip - s.positions[i]).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-12);
      EXPECT_LT(angle_between(moves[k].axis, s.axes[i]), 2e-6);
      e += s.extrusion[i];
      EXPECT_NEAR(moves[k].e, e, 0.5e-5 + 1e-9);
      EXPECT_EQ(moves[k].feed, o.print_feed);
    }
  }
  EXPECT_EQ(layers, 1);
  EXPECT_NEAR(plan.stats.filament_mm, e, 1e-9);
}

// A thin-wall pass's bead width (path's Pass::bead_width) goes into a ;WIDTH: line after its
// ;LAYER: line and back; passes at s_d write none. A ;WIDTH: line elsewhere is refused.
TEST(GStar, ThinWallWidthRoundTripsThroughItsWidthLine) {
  path::Toolpath tp;
  tp.passes.push_back(disk_pass(8, 0.5, 0));
  tp.passes.push_back(disk_pass(8, 1.0, 0));
  tp.passes[1].order = 1, tp.passes[1].patch = 1, tp.passes[1].bead_width = 0.4375;
  const MovePlan plan = plan_moves(tp, {rectangle(-9, 9, -9, 9, 0.5), rectangle(-9, 9, -9, 9, 1.0)}, TravelOptions{});
  const std::string text = write_gstar(plan.moves, GStarSetup{});
  EXPECT_NE(text.find("\n;LAYER:1 DELTA:1.0000 PATCH:1 PASS:1/1\n;WIDTH:0.4375\n"), std::string::npos);
  EXPECT_EQ(text.find(";WIDTH:", text.find(";WIDTH:") + 1), std::string::npos);  // one
  std::vector<double> widths;
  for (const Move& m : parse_gstar(text, "print.gcode"))
    if (m.kind == Move::Kind::Layer) widths.push_back(m.layer.width);
  EXPECT_EQ(widths, (std::vector<double>{0.0, 0.4375}));
  for (const char* bad : {";WIDTH:0.5\n;LAYER:0 DELTA:0.5 PATCH:0 PASS:1/1\n", ";LAYER:0 DELTA:0.5 PATCH:0 PASS:1/1\n;WIDTH:-1\n"})
    EXPECT_THROW(parse_gstar(bad, "bad.gcode"), InputError) << bad;
}

TEST(GStar, BadLinesNameTheFileAndLine) {
  try {
    parse_gstar(";LAYER:0 DELTA:0.5 PATCH:0 PASS:1/1\nG1 X1 Y2 Zx I0 J0 K0 E1 F100\n", "bad.gcode");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.gcode:2"), std::string::npos) << e.what();
  }
}

TEST(GStar, EveryPatchAndPassOpensWithALayerLine) {
  // One patch in two sub-layer passes (Fig. 18), then a patch of the next level.
  path::Toolpath tp;
  for (int j : {1, 2}) {
    path::Pass p = disk_pass(2, 0.4 * j, 0);
    p.order = 0;
    p.patch = 0;
    p.pass = j;
    p.pass_count = 2;
    tp.passes.push_back(p);
  }
  path::Pass next = disk_pass(2, 1.2, 0);
  next.order = 1;
  next.patch = 1;
  next.delta = 1.25;
  tp.passes.push_back(next);
  const MovePlan plan = plan_moves(tp, {rectangle(-3, 3, -3, 3, 0.8), rectangle(-3, 3, -3, 3, 1.2)}, TravelOptions{});
  const std::string text = write_gstar(plan.moves, GStarSetup{});
  std::vector<std::string> layers;
  std::string_view rest = text;
  for (std::string_view line; next_line(rest, line);)
    if (line.starts_with(";LAYER:")) layers.emplace_back(line);
  EXPECT_EQ(layers, (std::vector<std::string>{";LAYER:0 DELTA:0.4000 PATCH:0 PASS:1/2", ";LAYER:0 DELTA:0.8000 PATCH:0 PASS:2/2",
                                              ";LAYER:1 DELTA:1.2500 PATCH:1 PASS:1/1"}));
  // The fan starts with print position 1.
  EXPECT_GT(text.find("M106 S255"), text.find(";LAYER:1 "));
}
