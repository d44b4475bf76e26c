// The post stage: G*-code (Section 3), travels checked against the printed part, tilting-
// rotary table kinematics and machine G-code, and the runner's side-file check.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "cli.h"
#include "error.h"
#include "gstar_code.h"
#include "h5file.h"
#include "kinematics.h"
#include "machine_gcode.h"
#include "post_io.h"
#include "provenance.h"
#include "printer_files.h"
#include "report.h"
#include "runner.h"
#include "shapes.h"
#include "surface_trees.h"
#include "travel.h"

using namespace isolayer;
using namespace isolayer::post;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

Vec3 axis_at(double tilt, double azimuth) {
  return {std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt)};
}

MachineOptions table_machine(TableKind kind) {
  MachineOptions m;
  m.kind = kind;
  m.tilt_center = {3, -7, -60};
  m.rotary_center = {1.5, 2.5, 0};
  m.tilt_min = -100 * kDeg;
  m.tilt_max = 100 * kDeg;
  return m;
}

// A stroke along `points` with the given axes, ΔE by Eq. 12 at thickness τ (s_d = 1, r_m = 0.875).
path::Stroke stroke(const std::vector<Vec3>& points, const std::vector<Vec3>& axes, double tau = 0.5) {
  path::Stroke s;
  s.positions = points;
  s.axes = axes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    s.thickness.push_back(tau);
    s.extrusion.push_back(i == 0 ? 0.0 : tau * (points[i] - points[i - 1]).norm() / (kPi * 0.875 * 0.875));
  }
  return s;
}

// Concentric circles of radius 1..rings at height z, one stroke each; the axis leans out by
// `lean` per mm of radius (so that I J K are not all zero).
path::Pass disk_pass(int rings, double z, double lean) {
  path::Pass p;
  p.delta = z;
  for (int r = 1; r <= rings; ++r) {
    std::vector<Vec3> pts, axes;
    const int n = 12 * r;
    for (int i = 0; i <= n; ++i) {
      const double t = 2 * kPi * i / n;
      pts.emplace_back(r * std::cos(t), r * std::sin(t), z);
      axes.push_back(axis_at(lean * r, t));
    }
    p.strokes.push_back(stroke(pts, axes));
  }
  return p;
}

// A mesh of two triangles over [x0, x1] x [y0, y1] at height z.
// A ridge along y (|y| <= 20): two faces from x = -3 and 3 on the plate up to x = 0 at `height`.
TriangleMesh tent(double height) {
  TriangleMesh ridge;
  ridge.V.resize(6, 3);
  ridge.V << -3, -20, 0, 0, -20, height, 3, -20, 0, -3, 20, 0, 0, 20, height, 3, 20, 0;
  ridge.F.resize(4, 3);
  ridge.F << 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4;
  return ridge;
}

TriangleMesh rectangle(double x0, double x1, double y0, double y1, double z) {
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}

std::vector<Move> poses_only(const std::vector<Move>& moves) {
  std::vector<Move> out;
  for (const auto& m : moves)
    if (m.kind == Move::Kind::Print || m.kind == Move::Kind::Travel) out.push_back(m);
  return out;
}

}  // namespace

// ---- kinematics ----

TEST(Kinematics, InverseThenForwardGivesThePoseBackOnRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (TableKind kind : {TableKind::BC, TableKind::AC})
    for (int direction : {1, -1}) {
      MachineOptions m = table_machine(kind);
      m.tilt_direction = direction;
      m.rotary_direction = -direction;
      std::optional<JointPose> previous;
      for (int i = 0; i < 500; ++i) {
        const ToolPose pose{Vec3(200 * u(rng) - 100, 200 * u(rng) - 100, 100 * u(rng)),
                            axis_at((2 + 88 * u(rng)) * kDeg, 2 * kPi * u(rng))};
        const InverseResult r = inverse_kinematics(pose, previous, m);
        ASSERT_TRUE(r.joints) << r.problem;
        EXPECT_FALSE(r.singular);
        EXPECT_GE(r.joints->tilt, m.tilt_min);
        EXPECT_LE(r.joints->tilt, m.tilt_max);
        const ToolPose back = forward_kinematics(*r.joints, m);
        EXPECT_LT((back.tip - pose.tip).norm(), 1e-9);
        EXPECT_LT(angle_between(back.axis, pose.axis), 1e-12);
        previous = r.joints;
      }
    }
}

TEST(Kinematics, OfTheTwoSolutionsTheNearerOneIsTaken) {
  const MachineOptions m = table_machine(TableKind::BC);
  const ToolPose pose{Vec3(10, 0, 5), axis_at(30 * kDeg, 0.3)};
  // The B-C solutions are (B, C) = (-30°, -0.3) and (30°, π - 0.3).
  JointPose near_negative;
  near_negative.tilt = -25 * kDeg;
  near_negative.rotary = -0.2;
  JointPose near_positive;
  near_positive.tilt = 25 * kDeg;
  near_positive.rotary = kPi - 0.2;
  const auto a = inverse_kinematics(pose, near_negative, m), b = inverse_kinematics(pose, near_positive, m);
  ASSERT_TRUE(a.joints && b.joints);
  EXPECT_NEAR(a.joints->tilt, -30 * kDeg, 1e-12);
  EXPECT_NEAR(b.joints->tilt, 30 * kDeg, 1e-12);
  // Half a turn of the table apart, both giving the same pose.
  EXPECT_NEAR(a.joints->rotary, -0.3, 1e-12);
  EXPECT_NEAR(b.joints->rotary, kPi - 0.3, 1e-12);
  EXPECT_LT((forward_kinematics(*a.joints, m).tip - forward_kinematics(*b.joints, m).tip).norm(), 1e-9);
}

TEST(Kinematics, NearVerticalTheRotaryAxisIsHeld) {
  for (TableKind kind : {TableKind::BC, TableKind::AC}) {
    const MachineOptions m = table_machine(kind);
    JointPose previous;
    previous.rotary = 1.234;
    previous.tilt = 0.01;
    for (double tilt_deg : {0.0, 0.2, 0.5, 0.99})
      for (double azimuth : {0.0, 1.0, 2.5, 4.0}) {
        const ToolPose pose{Vec3(20, -10, 3), axis_at(tilt_deg * kDeg, azimuth)};
        const InverseResult r = inverse_kinematics(pose, previous, m);
        ASSERT_TRUE(r.joints);
        EXPECT_TRUE(r.singular);
        EXPECT_EQ(r.joints->rotary, previous.rotary) << "held";
        const ToolPose back = forward_kinematics(*r.joints, m);
        EXPECT_LT((back.tip - pose.tip).norm(), 1e-9) << "the tip stays exact";
        EXPECT_LE(angle_between(back.axis, pose.axis), tilt_deg * kDeg + 1e-12) << "the axis within its tilt";
      }
    // Just outside the zone the axis is exact again.
    const InverseResult r = inverse_kinematics({Vec3(1, 2, 3), axis_at(1.01 * kDeg, 2.0)}, previous, m);
    ASSERT_TRUE(r.joints);
    EXPECT_FALSE(r.singular);
    EXPECT_LT(angle_between(forward_kinematics(*r.joints, m).axis, axis_at(1.01 * kDeg, 2.0)), 1e-12);
  }
}

TEST(Kinematics, RotaryAxisStaysContinuousOverFullTurns) {
  for (TableKind kind : {TableKind::BC, TableKind::AC}) {
    const MachineOptions m = table_machine(kind);
    std::optional<JointPose> previous;
    double first = 0, last = 0;
    for (int i = 0; i <= 720; ++i) {  // two full turns of the axis about Z, 1° apart
      const InverseResult r = inverse_kinematics({Vec3(5, 5, 5), axis_at(40 * kDeg, i * kDeg)}, previous, m);
      ASSERT_TRUE(r.joints);
      if (previous) {
        EXPECT_NEAR(r.joints->rotary - previous->rotary, -kDeg, 1e-9) << "step " << i;
        EXPECT_NEAR(r.joints->tilt, previous->tilt, 1e-9) << "the tilt keeps its sign";
      } else {
        first = r.joints->rotary;
      }
      last = r.joints->rotary;
      previous = r.joints;
    }
    EXPECT_NEAR(first - last, 4 * kPi, 1e-9) << "two turns unwrapped, no jump of 360°";
  }
}

TEST(Kinematics, RotaryLimitsPickTheTurnInsideThem) {
  MachineOptions m = table_machine(TableKind::BC);
  m.rotary_min = -kPi;
  m.rotary_max = kPi;
  std::optional<JointPose> previous;
  for (int i = 0; i <= 400; i += 5) {
    const InverseResult r = inverse_kinematics({Vec3(5, 5, 5), axis_at(40 * kDeg, i * kDeg)}, previous, m);
    ASSERT_TRUE(r.joints);
    EXPECT_GE(r.joints->rotary, -kPi);
    EXPECT_LE(r.joints->rotary, kPi);
    previous = r.joints;
  }
}

// ---- G*-code ----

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

// ---- travels ----

TEST(Travel, StrokesAreJoinedByRetractLiftAcrossDownUnretract) {
  path::Toolpath tp;
  path::Pass p;
  p.strokes = {stroke({Vec3(0, 0, 0.5), Vec3(5, 0, 0.5)}, {Vec3::UnitZ(), Vec3::UnitZ()}),
               stroke({Vec3(5, 3, 0.5), Vec3(0, 3, 0.5)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
  tp.passes = {p};
  TravelOptions o;
  const MovePlan plan = plan_moves(tp, {rectangle(-1, 6, -1, 4, 0.5)}, o);
  using K = Move::Kind;
  std::vector<K> kinds;
  for (const auto& m : plan.moves) kinds.push_back(m.kind);
  const std::vector<K> expected = {K::Layer, K::Retract, K::Travel, K::Travel, K::Retract, K::Print,
                                   K::Retract, K::Travel, K::Travel, K::Travel, K::Retract, K::Print, K::Travel};
  EXPECT_EQ(kinds, expected);
  const auto& m = plan.moves;
  EXPECT_NEAR(m[6].e, m[5].e - o.retract_mm, 1e-12);
  EXPECT_TRUE(m[7].tip.isApprox(Vec3(5, 0, 0.5 + o.lift_mm)));  // lift along the axis
  EXPECT_TRUE(m[8].tip.isApprox(Vec3(5, 3, 0.5 + o.lift_mm)));  // across
  EXPECT_TRUE(m[9].tip.isApprox(Vec3(5, 3, 0.5)));              // down
  EXPECT_NEAR(m[10].e, m[5].e, 1e-12);
  EXPECT_EQ(plan.stats.lifted_higher, 0u);
}

TEST(Travel, ATravelThatWouldCrossThePartIsLifted) {
  // A ridge 6 mm high printed first (print position 0); then two strokes on either side of it
  // at position 1. A travel 2 mm up would cut through the ridge.
  const TriangleMesh ridge = tent(6);
  path::Toolpath tp;
  path::Pass top;
  top.order = 0;
  top.patch = 0;
  top.strokes = {stroke({Vec3(0, -10, 6), Vec3(0, 10, 6)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
  path::Pass sides;
  sides.order = 1;
  sides.patch = 1;
  sides.strokes = {stroke({Vec3(-10, 0, 0.5), Vec3(-10, 5, 0.5)}, {Vec3::UnitZ(), Vec3::UnitZ()}),
                   stroke({Vec3(10, 5, 0.5), Vec3(10, 0, 0.5)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
  tp.passes = {top, sides};
  TriangleMesh flanks = rectangle(-15, -4, -20, 20, 0.5);
  const TravelOptions o;
  const MovePlan plan = plan_moves(tp, {ridge, flanks}, o);
  EXPECT_GE(plan.stats.lifted_higher + plan.stats.over_the_top, 1u);
  EXPECT_EQ(plan.stats.unresolved, 0u);
  // Brute force: every point of every transit (between the lift and the descent) keeps the
  // clearance from the ridge.
  const auto distance_to_ridge = [&](const Vec3& q) {
    double best = 1e9;
    for (int f = 0; f < ridge.F.rows(); ++f) {
      const Vec3 a = ridge.V.row(ridge.F(f, 0)), b = ridge.V.row(ridge.F(f, 1)), c = ridge.V.row(ridge.F(f, 2));
      const Vec3 n = (b - a).cross(c - a).normalized();
      const Vec3 p = q - n * n.dot(q - a);  // the ridge's faces are planar rectangles: clamp in the plane
      const Vec3 e1 = (b - a), e2 = (c - a);
      Eigen::Matrix<double, 3, 2> E;
      E << e1, e2;
      Eigen::Vector2d st = (E.transpose() * E).ldlt().solve(E.transpose() * (p - a));
      st = st.cwiseMax(0);
      if (st.sum() > 1) st /= st.sum();
      best = std::min(best, (a + E * st - q).norm());
    }
    return best;
  };
  const auto& m = plan.moves;
  bool crossed = false;
  for (std::size_t i = 1; i < m.size(); ++i) {
    if (m[i].kind != Move::Kind::Travel || m[i - 1].kind != Move::Kind::Travel) continue;
    if (m[i].tip.x() * m[i - 1].tip.x() >= 0) continue;  // only what crosses x = 0
    crossed = true;
    for (int s = 0; s <= 200; ++s) {
      const Vec3 q = m[i - 1].tip + (m[i].tip - m[i - 1].tip) * (s / 200.0);
      EXPECT_GE(distance_to_ridge(q), 0.95 * o.clearance_mm) << "at " << q.transpose();
    }
  }
  EXPECT_TRUE(crossed);
}

// A travel over a ridge (a tent 9 mm high, printed first) between two strokes 10.5 mm up on
// either side, the axis leaning 45° along the travel: lifted 2 mm along the axis the tip
// passes 2.9 mm over the ridge (clear for the tip), but the swept heater block's bottom rim
// (10 mm up the axis, radius 15.23) is 3.7 mm below the tip: 0.8 mm into the ridge. With the
// head the planner lifts higher (4 mm: its rim 0.6 mm over the ridge), and every pose of the
// routes it takes is clear of the ridge; with the tip alone it keeps the 2 mm lift.
TEST(Travel, ATravelOverARidgeIsLiftedHigherForTheHeaterBlockNotForTheTip) {
  const TriangleMesh ridge = tent(9);
  const Vec3 lean = Vec3(1, 0, 1).normalized();
  path::Toolpath tp;
  path::Pass top;
  top.order = 0, top.patch = 0;
  top.strokes = {stroke({Vec3(0, -10, 9), Vec3(0, 10, 9)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
  path::Pass sides;
  sides.order = 1, sides.patch = 1;
  sides.strokes = {stroke({Vec3(-30, 0, 10.5), Vec3(-30, 5, 10.5)}, {lean, lean}),
                   stroke({Vec3(30, 5, 10.5), Vec3(30, 0, 10.5)}, {lean, lean})};
  tp.passes = {top, sides};
  const std::vector<TriangleMesh> meshes = {ridge, rectangle(-31, -29, -1, 6, 10)};
  TravelOptions tip_only;
  const MovePlan without = plan_moves(tp, meshes, tip_only);
  EXPECT_EQ(without.stats.lifted_higher + without.stats.over_the_top + without.stats.searched, 0u);
  TravelOptions with = tip_only;
  with.head.emplace(machine::Printhead{}, machine::HeadCheckOptions{});
  const MovePlan plan = plan_moves(tp, meshes, with);
  EXPECT_EQ(plan.stats.lifted_higher, 1u);
  EXPECT_EQ(plan.stats.unresolved, 0u);
  EXPECT_GT(plan.stats.head_poses, 0u);
  // Every pose along the travels across x = 0, checked with the head against the ridge alone.
  const part::TriangleHierarchy tree(ridge, 0);
  class Ridge final : public machine::Obstacles {
   public:
    explicit Ridge(const part::TriangleHierarchy& t) : t_(t) {}
    machine::HeadHit within(const Vec3& c, double r) const override {
      return t_.any_within(c, r) ? machine::HeadHit::material : machine::HeadHit::none;
    }
   private:
    const part::TriangleHierarchy& t_;
  } obstacles(tree);
  const auto& m = plan.moves;
  int crossings = 0;
  for (std::size_t i = 1; i < m.size(); ++i) {
    if (m[i].kind != Move::Kind::Travel || m[i - 1].kind != Move::Kind::Travel || m[i].tip.x() * m[i - 1].tip.x() >= 0)
      continue;
    ++crossings;
    const machine::HeadPose a{m[i - 1].tip, m[i - 1].axis}, b{m[i].tip, m[i].axis};
    for (int s = 0; s <= 400; ++s)
      EXPECT_EQ(with.head->check(machine::interpolate(a, b, s / 400.0), obstacles), machine::HeadHit::none) << s;
    // And the 2 mm lift the tip alone takes would have hit.
    const machine::HeadPose low_a{a.tip - 2 * lean, lean}, low_b{b.tip - 2 * lean, lean};
    int hits = 0;
    for (int s = 0; s <= 400; ++s) hits += with.head->check(machine::interpolate(low_a, low_b, s / 400.0), obstacles) != machine::HeadHit::none;
    EXPECT_GT(hits, 0);
  }
  EXPECT_EQ(crossings, 1);
}

TEST(Travel, PatchesOfOnePrintPositionGoNearestFirst) {
  path::Toolpath tp;
  for (int patch : {0, 1, 2}) {
    path::Pass p;
    p.order = 0;
    p.patch = patch;
    const double x = patch == 0 ? 0 : patch == 1 ? 50 : 10;  // 0, then 10 (patch 2), then 50
    p.strokes = {stroke({Vec3(x, 0, 0.5), Vec3(x + 2, 0, 0.5)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
    tp.passes.push_back(p);
  }
  const TriangleMesh none;
  const MovePlan plan = plan_moves(tp, {none, none, none}, TravelOptions{});
  std::vector<int> order;
  for (const auto& m : plan.moves)
    if (m.kind == Move::Kind::Layer) order.push_back(m.layer.patch);
  EXPECT_EQ(order, (std::vector<int>{0, 2, 1}));
}

// ---- travels that need the search through free space ----

namespace {

// Exact distance from p to the triangle abc (closest point by Voronoi region, Ericson 5.1.5).
double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Brute force over every triangle of `meshes` and the bed plane z = 0.
double distance_to(const std::vector<TriangleMesh>& meshes, const Vec3& q) {
  double best = q.z();
  for (const auto& m : meshes)
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      best = std::min(best, triangle_distance(q, m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)), m.V.row(m.F(f, 2))));
  return best;
}

TriangleMesh wall_x0(double y0, double y1, double z1) {
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << 0, y0, 0, 0, y1, 0, 0, y1, z1, 0, y0, z1;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}

// The runs of consecutive travel moves, each from its first waypoint to the next stroke's start.
std::vector<std::vector<Move>> travel_runs(const std::vector<Move>& moves) {
  std::vector<std::vector<Move>> runs;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    if (moves[i].kind != Move::Kind::Travel) continue;
    if (i == 0 || moves[i - 1].kind != Move::Kind::Travel) runs.emplace_back();
    runs.back().push_back(moves[i]);
  }
  return runs;
}

// Pockets under a printed roof (z = 10) either side of a printed wall (x = 0) that reaches up
// to it: from the roof's top into the pocket x < 0, and from there into x > 0, no lift along
// the vertical axes and no route over the top is clear; the way is around the wall's end.
struct Pockets {
  std::vector<TriangleMesh> patches = {test::combined(rectangle(-10, 10, -10, 10, 10), wall_x0(-10, 10, 10)),
                                       rectangle(-8, 8, -4, 4, 0.5)};
  path::Toolpath toolpath;
  Pockets() {
    const std::vector<Vec3> up = {Vec3::UnitZ(), Vec3::UnitZ()};
    path::Pass roof;
    roof.strokes = {stroke({Vec3(-4, 0, 10), Vec3(4, 0, 10)}, up)};
    path::Pass floor;
    floor.order = 1;
    floor.patch = 1;
    floor.strokes = {stroke({Vec3(-5, -2, 0.5), Vec3(-5, 2, 0.5)}, up), stroke({Vec3(5, 2, 0.5), Vec3(5, -2, 0.5)}, up)};
    toolpath.passes = {roof, floor};
  }
};

}  // namespace

TEST(Travel, ASubLayerPassIsCheckedAgainstItsStrandsNotTheLayerAboveIt) {
  // A layer 3 mm thick printed in two passes (Fig. 18): the lift from the first pass at z = 1.5
  // to 3.5 comes within 0.5 mm of the layer's top, which is not printed yet; its own strands
  // (the ribbons through the tips) are 2 mm below.
  path::Toolpath tp;
  for (int j : {1, 2}) {
    path::Pass p;
    p.pass = j;
    p.pass_count = 2;
    const double z = 1.5 * j;
    p.strokes = {stroke({Vec3(0, 0, z), Vec3(5, 0, z)}, {Vec3::UnitZ(), Vec3::UnitZ()}),
                 stroke({Vec3(5, 3, z), Vec3(0, 3, z)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
    tp.passes.push_back(p);
  }
  const MovePlan plan = plan_moves(tp, {rectangle(-1, 6, -1, 4, 3)}, TravelOptions{});
  EXPECT_EQ(plan.stats.travels, 4u);
  EXPECT_EQ(plan.stats.lifted_higher + plan.stats.over_the_top + plan.stats.searched, 0u);
  EXPECT_EQ(plan.stats.unresolved, 0u);
}

TEST(TravelSearch, RoutesAroundAWallUnderARoofKeepingTheClearance) {
  const Pockets pockets;
  const TravelOptions o;
  const MovePlan plan = plan_moves(pockets.toolpath, pockets.patches, o);
  EXPECT_EQ(plan.stats.searched, 2u);
  EXPECT_EQ(plan.stats.unresolved, 0u);
  EXPECT_TRUE(plan.stats.unresolved_travels.empty());
  const auto runs = travel_runs(plan.moves);
  ASSERT_EQ(runs.size(), 4u);  // into the first stroke, the two searched travels, the last lift
  for (std::size_t r = 1; r <= 2; ++r) {
    const auto& run = runs[r];
    ASSERT_GE(run.size(), 4u) << "a searched route has waypoints beside the lifts";
    // The axis turns only between the ends: the strokes' axes at the first and last waypoint.
    EXPECT_TRUE(run.front().axis.isApprox(Vec3::UnitZ()));
    EXPECT_TRUE(run[run.size() - 2].axis.isApprox(Vec3::UnitZ()));
    // Every checked segment (between the first and the last waypoint) keeps the clearance at
    // its sampled points, and, between samples, within half a sample spacing of it.
    bool around = false;
    for (std::size_t i = 1; i + 1 < run.size(); ++i) {
      const Vec3 a = run[i - 1].tip, b = run[i].tip;
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / o.sample_mm)));
      for (int k = 0; k <= n; ++k) {
        const Vec3 q = a + (b - a) * (static_cast<double>(k) / n);
        EXPECT_GE(distance_to(pockets.patches, q), o.clearance_mm - 1e-9) << "at " << q.transpose();
      }
      for (int k = 0; k <= 400; ++k) {
        const Vec3 q = a + (b - a) * (k / 400.0);
        EXPECT_GE(distance_to(pockets.patches, q), o.clearance_mm - o.sample_mm / 2) << "at " << q.transpose();
      }
      around = around || std::abs(b.y()) > 10 + o.clearance_mm - 1e-9 || std::abs(b.x()) > 10 + o.clearance_mm - 1e-9;
    }
    EXPECT_TRUE(around) << "travel " << r << " passes the roof's edge";
  }
}

TEST(TravelSearch, SameRoutesEveryTime) {
  const Pockets pockets;
  const MovePlan a = plan_moves(pockets.toolpath, pockets.patches, TravelOptions{});
  const MovePlan b = plan_moves(pockets.toolpath, pockets.patches, TravelOptions{});
  ASSERT_EQ(a.moves.size(), b.moves.size());
  for (std::size_t i = 0; i < a.moves.size(); ++i) {
    EXPECT_EQ(a.moves[i].tip, b.moves[i].tip) << i;
    EXPECT_EQ(a.moves[i].axis, b.moves[i].axis) << i;
  }
  EXPECT_EQ(a.stats.search_expanded, b.stats.search_expanded);
}

TEST(TravelSearch, AnEnclosedStrokeIsReportedUnresolvedNotRouted) {
  // A closed printed box over the second stroke of the floor: no route reaches it.
  const std::vector<TriangleMesh> patches = {test::box(2, -4, 0, 8, 4, 6), rectangle(-8, 8, -4, 4, 0.5)};
  const std::vector<Vec3> up = {Vec3::UnitZ(), Vec3::UnitZ()};
  path::Pass lid;
  lid.strokes = {stroke({Vec3(3, 0, 6), Vec3(7, 0, 6)}, up)};
  path::Pass floor;
  floor.order = 1;
  floor.patch = 1;
  floor.strokes = {stroke({Vec3(-5, -2, 0.5), Vec3(-5, 2, 0.5)}, up), stroke({Vec3(5, 2, 0.5), Vec3(5, -2, 0.5)}, up)};
  path::Toolpath tp;
  tp.passes = {lid, floor};
  const MovePlan plan = plan_moves(tp, patches, TravelOptions{});
  EXPECT_EQ(plan.stats.unresolved, 1u);
  ASSERT_EQ(plan.stats.unresolved_travels.size(), 1u);
  const UnresolvedTravel& u = plan.stats.unresolved_travels[0];
  EXPECT_EQ(u.travel, 2u);  // 0: to the lid, 1: to the first floor stroke, 2: into the box
  EXPECT_EQ(u.layer.patch, 1);
  EXPECT_TRUE(u.from.isApprox(Vec3(-5, 2, 0.5)));
  EXPECT_TRUE(u.to.isApprox(Vec3(5, 2, 0.5)));
  EXPECT_GT(plan.stats.search_expanded, 0u);
}

namespace {

// `m` without the faces lying in the plane z = `z` (a box with its bottom open).
TriangleMesh without_faces_at(const TriangleMesh& m, double z) {
  std::vector<Eigen::Vector3i> kept;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (!(m.V(m.F(f, 0), 2) == z && m.V(m.F(f, 1), 2) == z && m.V(m.F(f, 2), 2) == z)) kept.push_back(m.F.row(f));
  TriangleMesh out;
  out.V = m.V;
  out.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) out.F.row(static_cast<Eigen::Index>(f)) = kept[f].transpose();
  return out;
}

// A room printed first (walls and roof of [-2, 2] x [-6, 6] x [5.5, 9], open below), then a
// shelf at z = 5 under it and on beyond it to y = 14, 0.5 mm below the walls' lower edges:
// once the shelf is printed the room is closed to anything that keeps the clearance. The
// shelf's two strokes run along y with the nozzle leaning along the shelf (as where a layer
// folds, cf. cow.obj), the first in the room tilted up, the second beyond it tilted down: from
// the first stroke's end the first free escape (travel.h) leads up into the closed room, the
// only way on is the one down under the shelf.
struct Room {
  std::vector<TriangleMesh> patches = {without_faces_at(test::box(-2, -6, 5.5, 2, 6, 9), 5.5), rectangle(-2, 2, -6, 14, 5)};
  path::Toolpath toolpath;
  Room() {
    path::Pass roof;
    roof.strokes = {stroke({Vec3(0, -4, 9), Vec3(0, 4, 9)}, {Vec3::UnitZ(), Vec3::UnitZ()})};
    path::Pass shelf;
    shelf.order = 1;
    shelf.patch = 1;
    const Vec3 up = Vec3(1, 0, 0.3).normalized(), down = Vec3(-1, 0, -0.3).normalized();
    shelf.strokes = {stroke({Vec3(-1, -3, 5), Vec3(-1, 3, 5)}, {up, up}), stroke({Vec3(1, 9, 5), Vec3(1, 12, 5)}, {down, down})};
    toolpath.passes = {roof, shelf};
  }
};

}  // namespace

TEST(TravelSearch, AStrokeEndWithFreeSpaceOnTwoSidesLeavesByTheSideThatLeadsOn) {
  const Room room;
  const TravelOptions o;
  const MovePlan plan = plan_moves(room.toolpath, room.patches, o);
  EXPECT_EQ(plan.stats.unresolved, 0u);  // before every escape was a candidate: travel 2, the room's
  EXPECT_EQ(plan.stats.searched, 2u);    // only free escape from the first stroke's end, unresolved
  const auto runs = travel_runs(plan.moves);
  ASSERT_EQ(runs.size(), 4u);  // into the roof stroke, into the room, to the second stroke, the last lift
  const auto& run = runs[2];
  ASSERT_GE(run.size(), 3u);
  // Out under the shelf, not up into the closed room: the checked part of the route (from the
  // first waypoint to the last) starts below the shelf, never enters the room and keeps the
  // clearance from everything printed, the shelf's own strokes included.
  const std::vector<TriangleMesh> printed = {room.patches[0], room.patches[1]};
  for (std::size_t i = 1; i + 1 < run.size(); ++i) {
    const Vec3 a = run[i - 1].tip, b = run[i].tip;
    for (int k = 0; k <= 200; ++k) {
      const Vec3 q = a + (b - a) * (k / 200.0);
      EXPECT_FALSE(std::abs(q.x()) < 2 && std::abs(q.y()) < 6 && q.z() > 5 && q.z() < 9) << "at " << q.transpose();
      EXPECT_GE(distance_to(printed, q), o.clearance_mm - o.sample_mm / 2) << "at " << q.transpose();
    }
  }
  EXPECT_LT(run.front().tip.z(), 5 - o.clearance_mm);
  // Each end of the route a short move from its stroke end.
  EXPECT_LE((run.front().tip - Vec3(-1, 3, 5)).norm(), o.lift_mm + 1e-9);
  EXPECT_LE((run[run.size() - 2].tip - Vec3(1, 9, 5)).norm(), o.lift_mm + 1e-9);
  EXPECT_TRUE(run.back().tip.isApprox(Vec3(1, 9, 5)));
}

TEST(TravelSearch, OfSeveralEndsTheCheapestRouteIsTaken) {
  // No printed material: from two starts to two goals the search takes the pair with the
  // cheapest sum of end costs and lattice length (1 mm lattice, 26 neighbours): 0.5 + 10 + 1 =
  // 11.5 beats 3 + 10 + 0 = 13 and 0.5 + (4√2 + 6) + 0 = 12.2, though that last pair is 11.3
  // in a straight line: the pairs are compared on the lattice, before string pulling.
  const FreeSpace space{[](const Vec3&) { return std::numeric_limits<double>::infinity(); }, 1.0, 0.5};
  const std::vector<RouteEnd> from = {{Vec3(0, 0, 5), 3.0}, {Vec3(0, 4, 5), 0.5}};
  const std::vector<RouteEnd> to = {{Vec3(10, 0, 5), 0.0}, {Vec3(10, 4, 5), 1.0}};
  const Eigen::AlignedBox3d box(Vec3(-5, -5, 0), Vec3(15, 10, 10));
  const RouteSearch r = search_route(from, to, box, space, RouteSearchOptions{});
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_TRUE(r.points.front().isApprox(Vec3(0, 4, 5)));
  EXPECT_TRUE(r.points.back().isApprox(Vec3(10, 4, 5)));
  EXPECT_TRUE(search_route({}, to, box, space, RouteSearchOptions{}).points.empty());
}

TEST(TravelSearch, ABudgetTooSmallCountsTheTravelUnresolved) {
  const Pockets pockets;
  TravelOptions o;
  o.search.max_expanded = 1;
  const MovePlan plan = plan_moves(pockets.toolpath, pockets.patches, o);
  EXPECT_EQ(plan.stats.searched, 0u);
  EXPECT_EQ(plan.stats.unresolved, 2u);
}

// ---- machine G-code ----

namespace {

std::vector<Move> one_move(const Vec3& from, const Vec3& from_axis, const Vec3& to, const Vec3& to_axis, double feed) {
  Move layer;
  layer.kind = Move::Kind::Layer;
  Move a;
  a.kind = Move::Kind::Travel;
  a.tip = from;
  a.axis = from_axis;
  Move b;
  b.kind = Move::Kind::Print;
  b.tip = to;
  b.axis = to_axis;
  b.e = 1;
  b.feed = feed;
  return {layer, a, b};
}

// The F word of the last G1 line.
double last_feed(const std::string& text) {
  const auto at = text.rfind(" G1 X");
  const auto f = text.find(" F", at);
  return std::stod(text.substr(f + 2, text.find('\n', f) - f - 2));
}

}  // namespace

TEST(MachineCode, InverseTimeFeedOfAKnownMove) {
  // 10 mm at 600 mm/min take one second: G93's F is 1 / (1/60 min) = 60.
  MachineCodeOptions o;
  o.machine = table_machine(TableKind::BC);
  o.inverse_time = true;
  const auto moves = one_move(Vec3(0, 0, 1), Vec3::UnitZ(), Vec3(10, 0, 1), Vec3::UnitZ(), 600);
  const MachineCode code = write_machine_gcode(moves, o, GStarSetup{});
  EXPECT_NE(code.text.find("\nG93\n"), std::string::npos);
  EXPECT_NEAR(last_feed(code.text), 60.0, 1e-9);
  EXPECT_NEAR(code.time_min, 1.0 / 60, 1e-12);
  // Plain F on the same move with the table still: the tip speed itself.
  o.inverse_time = false;
  EXPECT_NEAR(last_feed(write_machine_gcode(moves, o, GStarSetup{}).text), 600.0, 1e-9);
}

TEST(MachineCode, PlainFeedIsCompensatedForTheTableMotion) {
  // The tip moves 10 mm while the table tilts by 20°: the machine's linear axes travel farther
  // than 10 mm (the part swings about the tilt axis 60 mm below), and F must make that take as long as 10 mm at 600 mm/min.
  MachineCodeOptions o;
  o.machine = table_machine(TableKind::BC);
  o.tolerance = 1e3;  // one line, so the F is that of the whole move
  const auto moves = one_move(Vec3(0, 0, 1), Vec3::UnitZ(), Vec3(10, 0, 1), axis_at(20 * kDeg, 0), 600);
  const MachineCode code = write_machine_gcode(moves, o, GStarSetup{});
  const auto a = inverse_kinematics({moves[1].tip, moves[1].axis}, std::nullopt, o.machine);
  const auto b = inverse_kinematics({moves[2].tip, moves[2].axis}, a.joints, o.machine);
  const double machine_length = (b.joints->linear - a.joints->linear).norm();
  EXPECT_GT(machine_length, 11.0);
  EXPECT_NEAR(last_feed(code.text), machine_length / (10.0 / 600), 1e-3);
}

TEST(MachineCode, MovesAreSubdividedToKeepTheTipOnTheSegment) {
  MachineCodeOptions o;
  o.machine = table_machine(TableKind::AC);
  const auto moves = one_move(Vec3(30, 20, 1), axis_at(5 * kDeg, 0.5), Vec3(40, 20, 1), axis_at(45 * kDeg, 2.0), 600);
  const MachineCode code = write_machine_gcode(moves, o, GStarSetup{});
  EXPECT_GT(code.added_by_subdivision, 3u);
  EXPECT_LE(code.max_deviation_mm, o.tolerance);
  const ReplayReport r = replay_machine_gcode(code.text, moves, o.machine);
  EXPECT_EQ(r.matched, 2u);
  EXPECT_LT(r.max_position_error, 1e-6);
  EXPECT_LT(r.max_axis_error, 1e-6);
  EXPECT_LE(r.max_deviation, o.tolerance * 1.05);  // sampled densely by the subdivision, checked here at the lines
}

TEST(MachineCode, APoseBeyondALimitStopsWithTheLayerAndMove) {
  MachineCodeOptions o;
  o.machine = table_machine(TableKind::BC);
  o.machine.tilt_min = -30 * kDeg;
  o.machine.tilt_max = 30 * kDeg;
  o.source = "print.gcode";
  auto moves = one_move(Vec3(0, 0, 1), Vec3::UnitZ(), Vec3(10, 0, 1), axis_at(50 * kDeg, 1), 600);
  moves[0].layer.order = 7;
  try {
    write_machine_gcode(moves, o, GStarSetup{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("print.gcode: layer 7"), std::string::npos) << what;
    EXPECT_NE(what.find("move 2 at X10.000 Y0.000 Z1.000"), std::string::npos) << what;
    EXPECT_NE(what.find("B = "), std::string::npos) << what;
    EXPECT_NE(what.find("outside its limits [-30.000, 30.000]"), std::string::npos) << what;
  }
}

TEST(MachineCode, ReplayOfAWholeDomeReproducesTheGStarCode) {
  // A dome-like layer whose axes lean up to 60°, through both tables, G94 and G93.
  path::Toolpath tp;
  path::Pass p = disk_pass(12, 0.5, 5 * kDeg);
  p.patch = 0;
  tp.passes = {p};
  const MovePlan plan = plan_moves(tp, {rectangle(-13, 13, -13, 13, 0.5)}, TravelOptions{});
  const std::vector<Move> written = parse_gstar(write_gstar(plan.moves, GStarSetup{}), "print.gcode");
  for (TableKind kind : {TableKind::BC, TableKind::AC})
    for (bool g93 : {false, true}) {
      MachineCodeOptions o;
      o.machine = table_machine(kind);
      o.inverse_time = g93;
      const MachineCode code = write_machine_gcode(written, o, GStarSetup{});
      const ReplayReport r = replay_machine_gcode(code.text, written, o.machine);
      EXPECT_EQ(r.matched, poses_only(written).size());
      EXPECT_LT(r.max_position_error, 1e-6);
      EXPECT_LT(r.max_axis_error, 1e-6);
      EXPECT_LE(r.max_axis_error_singular, o.machine.singular_angle);
      EXPECT_LE(r.max_deviation, 1.05 * o.tolerance);
    }
}

// ---- the stage's files and the runner's side-file check ----

// The viewer's marks of the points whose axis the head clearance turned: each names the line
// of the G*-code move that ends at the point (a print move; for a stroke's first point the
// travel's last move onto it), with the angle; strokes not checked give none.
TEST(PostFiles, TheViewerMarksThePointsWhoseAxisTheClearanceTurned) {
  path::Toolpath tp;
  tp.passes = {disk_pass(3, 0.5, 3 * kDeg)};
  ASSERT_EQ(tp.passes[0].strokes.size(), 3u);
  struct Expected {
    Vec3 at;
    double angle;
    bool first;
  };
  std::vector<Expected> expected;
  for (int k = 0; k < 2; ++k) {  // the third ring: not checked
    path::Stroke& s = tp.passes[0].strokes[std::size_t(k)];
    s.clearance_change.assign(s.size(), 0.0);
    for (std::size_t i = 0; i < s.size(); ++i)
      if ((k == 0 && i % 3 == 1) || i == 0) {  // ring 1: every third point from the second; both rings' first
        s.clearance_change[i] = 0.001 * double(i + 1) + 0.1 * k;
        expected.push_back({s.positions[i], s.clearance_change[i], i == 0});
      }
  }
  PostOptions o;
  const PrinterFiles files = make_printer_files(tp, {rectangle(-4, 4, -4, 4, 0.5)}, o, {"test"}, "volume");
  const ViewerPlan& plan = files.viewer_plan;
  EXPECT_EQ(plan.layers_method, "volume");
  EXPECT_TRUE(plan.clearance_checked);
  ASSERT_EQ(plan.clearance.size(), expected.size());
  EXPECT_EQ(files.viewer, viewer_html(files.gstar, plan));
  const std::vector<Move> written = parse_gstar(files.gstar, "print.gcode");
  std::map<std::size_t, std::size_t> by_line;
  for (std::size_t i = 0; i < written.size(); ++i) by_line[written[i].line] = i;
  std::size_t firsts = 0;
  for (const ClearanceMark& m : plan.clearance) {
    ASSERT_EQ(by_line.count(m.line), 1u) << "line " << m.line << " holds no move";
    const std::size_t w = by_line[m.line];
    // The expected point this mark is (positions are distinct across the rings).
    const auto e = std::find_if(expected.begin(), expected.end(),
                                [&](const Expected& x) { return (x.at - written[w].tip).norm() < 1e-4; });
    ASSERT_NE(e, expected.end()) << "line " << m.line << " ends at no marked point: " << written[w].tip.transpose();
    EXPECT_DOUBLE_EQ(m.angle, e->angle);
    if (e->first) {
      ++firsts;
      EXPECT_NE(written[w].kind, Move::Kind::Print) << "a stroke's first point is reached by its travel";
      ASSERT_LT(w + 1, written.size());
      EXPECT_EQ(written[w + 1].kind, Move::Kind::Print) << "the stroke's first print move follows";
    } else {
      EXPECT_EQ(written[w].kind, Move::Kind::Print);
    }
  }
  EXPECT_EQ(firsts, 2u);
  for (std::size_t i = 1; i < plan.clearance.size(); ++i) EXPECT_LT(plan.clearance[i - 1].line, plan.clearance[i].line);

  // post.h5 records the plan: `isolayer view` makes the same page again from the run's files,
  // and a plain one (saying why) for a G*-code post.h5 did not write.
  const auto dir = test::temp_dir("post_viewer_plan");
  write_post(dir / "post.h5", files, "bc", 1.75, {}, h5::Provenance{});
  EXPECT_EQ(test::read_text(dir / kViewerFile), files.viewer);
  const auto again = test::run_program("isolayer", {"view", (dir / kGStarFile).string(), "-o", (dir / "again.html").string()});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(test::read_text(dir / "again.html"), files.viewer);
  test::write_text(dir / kGStarFile, files.gstar + "; edited\n");
  const auto edited = test::run_program("isolayer", {"view", (dir / kGStarFile).string(), "-o", (dir / "edited.html").string()});
  ASSERT_EQ(edited.status, 0) << edited.err;
  EXPECT_NE(edited.err.find("is of another G*-code"), std::string::npos) << edited.err;
  EXPECT_EQ(test::read_text(dir / "edited.html"), viewer_html(files.gstar + "; edited\n"));

  // Without the clearance checked: nothing to mark, and the page says so.
  path::Toolpath unchecked;
  unchecked.passes = {disk_pass(3, 0.5, 3 * kDeg)};
  const ViewerPlan none = make_printer_files(unchecked, {rectangle(-4, 4, -4, 4, 0.5)}, o, {"test"}, "surface").viewer_plan;
  EXPECT_FALSE(none.clearance_checked);
  EXPECT_TRUE(none.clearance.empty());
}

TEST(PostFiles, SideFilesThatChangeMakeTheArtefactStale) {
  path::Toolpath tp;
  path::Pass p = disk_pass(3, 0.5, 3 * kDeg);
  tp.passes = {p};
  PostOptions o;
  o.kinematics = "bc";
  o.machine = MachineCodeOptions{};
  const PrinterFiles files = make_printer_files(tp, {rectangle(-4, 4, -4, 4, 0.5)}, o, {"test"}, "surface");
  ASSERT_TRUE(files.replay);
  const auto dir = test::temp_dir("post_side_files");
  h5::Provenance prov;
  prov.stage = "post";
  prov.params_hash = "p";
  prov.build = "b";
  prov.inputs_hash = inputs_hash({});
  write_post(dir / "post.h5", files, "bc", 1.75, {}, prov);
  EXPECT_EQ(test::read_text(dir / "print.gcode"), files.gstar);
  EXPECT_EQ(test::read_text(dir / "print.bc.gcode"), files.machine->text);
  h5::Reader r(dir / "post.h5");
  r.validate("post");
  const auto report = nlohmann::json::parse(*r.string_attribute("", "report"));
  EXPECT_EQ(report["gcode"]["lines"].get<std::size_t>(), files.gstar_lines);
  EXPECT_GT(report["gcode"]["extruded_volume_mm3"].get<double>(), 0);
  EXPECT_GT(report["gcode"]["estimated_time_s"].get<double>(), 0);

  const auto stale = [&] { return run::stale_reason(dir / "post.h5", "post", "p", "b", {}); };
  EXPECT_EQ(stale(), std::nullopt);
  test::write_text(dir / "print.bc.gcode", files.machine->text + "; edited\n");
  EXPECT_EQ(stale(), std::optional<std::string>("side file print.bc.gcode changed"));
  test::write_text(dir / "print.bc.gcode", files.machine->text);
  EXPECT_EQ(stale(), std::nullopt);
  std::filesystem::remove(dir / "print.gcode");
  EXPECT_EQ(stale(), std::optional<std::string>("side file print.gcode is missing"));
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

TEST(RunSummary, TellsLayersHtPathFilamentAndTime) {
  const auto report = nlohmann::json::parse(R"({
    "layers": {"count": 75, "thickness_mm": {"min": 0.3, "median": 0.5, "max": 1.2}},
    "ht": {"threshold": 1.5, "curved": {"fraction_above": 0.0043, "p99": 1.43}, "planar": {"fraction_above": 0.042, "p99": 2.01}},
    "path": {"length_mm": 128518.7, "points": 437517, "passes": 169},
    "gcode": {"file": "print.gcode", "filament_mm": 39904.9, "extruded_volume_mm3": 95982.7, "estimated_time_s": 6660}})");
  const auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "layers: 75, thickness 0.30 / 0.50 / 1.20 mm (min / median / max)");
  EXPECT_EQ(lines[1], "HT > 1.50: curved 0.43 % of boundary points (p99 1.43), planar 4.20 % (p99 2.01)");
  EXPECT_EQ(lines[2], "path: 128519 mm, 437517 points, 169 passes");
  EXPECT_EQ(lines[3], "filament: 39.90 m (96.0 cm³); estimated print time 1 h 51 min; print.gcode");
  EXPECT_TRUE(run::summary_lines(nlohmann::json::object()).empty());
}

// Patches narrower than a bead are warned of where they add up to a bead's footprint (path's
// "warn"), with the figures path.narrow_patches holds.
TEST(RunSummary, WarnsOfPatchesNarrowerThanABead) {
  auto report = nlohmann::json::parse(R"({"path": {"length_mm": 5968, "points": 20195, "passes": 11,
    "narrow_patches": {"count": 29, "area_mm2": 539.89, "warn": true,
                       "largest": {"layer": 13, "patch": 13, "area_mm2": 19.1, "width_mm": 0.58, "position_mm": [11.7, -0.2, 7.0]}}}})");
  auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "warning: 29 layer patches narrower than one bead are not printed (539.9 mm²; the largest 19.1 mm² at "
                      "layer 13): path.narrow_patches in report.json");
  report["path"]["narrow_patches"]["warn"] = false;  // a crest smaller than s_d²
  EXPECT_EQ(run::summary_lines(report).size(), 1u);
}

// The summary says plainly when curved layers are no better than planar ones, and gives the
// verifier's figures and verdict.
TEST(RunSummary, WarnsWhenCurvedIsNoBetterThanPlanarAndGivesTheVerdict) {
  const auto report = nlohmann::json::parse(R"({
    "ht": {"threshold": 1.5, "curved": {"fraction_above": 0.0664, "p99": 13.7}, "planar": {"fraction_above": 0.0549, "p99": 14.8}},
    "verify": {"volume_ratio": 1.361, "coverage": 0.929, "fraction_outside": 0.0973, "unsupported_area_mm2": 443.2,
               "planar_unsupported_area_mm2": 420.0, "collisions": {"material": 3000, "plate": 23}, "verdict": "fail",
               "accepted": false, "gcode": "print.gcode", "failures": ["deposited volume is 136.1 %"]}})");
  const auto lines = run::summary_lines(report);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "warning: these curved layers are no better than planar ones by HT (6.64 % of boundary points above 1.50 "
                      "against 5.49 %); slice.layers=volume may do better");
  // On volume layers the warning stands, without pointing to the method already in use (the
  // layers key adds its line first).
  auto on_volume = report;
  on_volume["layers"] = {{"method", "volume"}};
  EXPECT_EQ(run::summary_lines(on_volume)[2], "warning: these curved layers are no better than planar ones by HT (6.64 % of "
                                              "boundary points above 1.50 against 5.49 %)");
  EXPECT_EQ(lines[2], "verify: volume 136.1 % of the part, coverage 92.9 %, outside 9.73 %, unsupported 443 mm² (planar 420), "
                      "collisions 3023: fail");
  const auto rejection = run::plan_rejection(report, "out");
  ASSERT_TRUE(rejection);
  EXPECT_NE(rejection->find("out/print.gcode fails verification"), std::string::npos) << *rejection;
  EXPECT_NE(rejection->find("deposited volume is 136.1 %"), std::string::npos) << *rejection;
  auto accepted = report;
  accepted["verify"]["accepted"] = true;
  EXPECT_FALSE(run::plan_rejection(accepted, "out"));
  // Overhangs left by surface layers point to the volume field's layers; nothing else does.
  EXPECT_EQ(rejection->find("slice.layers=volume"), std::string::npos) << *rejection;
  auto overhangs = report;
  overhangs["layers"] = {{"method", "surface"}};
  overhangs["verify"]["failures"].push_back("unsupported bead footprint 45 mm²");
  EXPECT_NE(run::plan_rejection(overhangs, "out")->find("--set slice.layers=volume"), std::string::npos);
  overhangs["layers"]["method"] = "volume";
  EXPECT_EQ(run::plan_rejection(overhangs, "out")->find("slice.layers=volume"), std::string::npos);
}

// A path with points no supported axis keeps the head clear of rejects the plan (exit 3) unless
// machine.accept_collisions was set (collision.accepted), whatever the verifier said.
TEST(RunSummary, UnresolvedCollisionsRejectThePlanUnlessAccepted) {
  auto report = nlohmann::json::parse(R"({"collision": {"checked": 100, "repaired": 7, "unresolved": 2, "accepted": false},
                                          "verify": {"verdict": "pass", "accepted": false}})");
  const auto rejection = run::plan_rejection(report, "out");
  ASSERT_TRUE(rejection);
  EXPECT_NE(rejection->find("out/path.h5: the head cannot be kept clear at 2 points"), std::string::npos) << *rejection;
  EXPECT_NE(rejection->find("machine.accept_collisions=true"), std::string::npos) << *rejection;
  report["collision"]["accepted"] = true;
  EXPECT_FALSE(run::plan_rejection(report, "out"));
  report["collision"]["accepted"] = false;
  report["collision"]["unresolved"] = 0;
  EXPECT_FALSE(run::plan_rejection(report, "out"));
  // Post's travels without a clear route count too (its collision key adds them).
  report["collision"]["unresolved"] = 3;
  report["collision"]["travels_unresolved"] = 3;
  const auto travels = run::plan_rejection(report, "out");
  ASSERT_TRUE(travels);
  EXPECT_NE(travels->find("out/post.h5: the head cannot be kept clear at 0 points and on 3 travels"), std::string::npos) << *travels;
}
