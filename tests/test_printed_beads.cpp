// The beads a layer patch has printed so far, as the path stage's head check sees them
// (stages/path/printed_beads.h, issue 15: the head clears the current pass's earlier strokes):
// a straight bead's extent with analytic answers (its top at the tip's height, its sides half
// the width out), and the head beside an earlier stroke that rises above the tip.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "head_clearance.h"
#include "printed_beads.h"
#include "printhead.h"

using namespace isolayer;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A straight stroke from (x0, y, z) to (x1, y, z), upright, of thickness `tau`, 1 mm apart.
path::Stroke straight(double x0, double x1, double y, double z, double tau) {
  path::Stroke s;
  for (double x = x0; x <= x1 + 1e-9; x += 1) {
    s.positions.emplace_back(x, y, z);
    s.axes.push_back(Vec3::UnitZ());
    s.thickness.push_back(tau);
    s.extrusion.push_back(0.05);
    s.linked.push_back(false);
  }
  return s;
}

// The nozzle cone alone (tip radius 0.5, 30°, 10 mm) and its check against nothing printed.
struct ConeClearance {
  machine::HeadChecker checker{[] {
    machine::Printhead cone;
    cone.block.reset();
    cone.carriage.reset();
    return cone;
  }(), machine::HeadCheckOptions{}};
  machine::BuildPlate plate;
  path::HeadClearance clearance{{}, checker, plate};
};

}  // namespace

// A bead 0.4 mm thick and 0.6 wide under the line z = 1: nothing above its top (the tip's
// plane), its top within 0.14 τ/2 of that plane (but at its edges, rounded by τ/2: |y| <= 0.1
// is flat); its side at y = ±0.3, reached within the same bound at mid-height; nothing past
// its ends by more than that.
TEST(PrintedBeads, AStraightBeadLiesUnderItsTipOneWidthAcross) {
  path::PrintedBeads beads;
  beads.add(straight(0, 10, 0, 1, 0.4), 0.6);
  const double slack = 0.14 * 0.2;
  for (double x = 0; x <= 10; x += 0.05)
    for (double y : {-0.1, 0.0, 0.05, 0.1}) {
      EXPECT_FALSE(beads.any_within(Vec3(x, y, 1 + 1e-6), 1e-7)) << x << " " << y << ": above the tip's plane";
      EXPECT_TRUE(beads.any_within(Vec3(x, y, 1 + 1e-6), slack + 1e-6)) << x << " " << y << ": the top is flat";
    }
  // (the balls that hold the top edges bulge 0.21 τ/2 over the side, above mid-height)
  for (double x = 0.5; x <= 9.5; x += 0.5)
    for (double side : {-1.0, 1.0}) {
      EXPECT_FALSE(beads.any_within(Vec3(x, side * 0.35, 0.75), 0.05 - 1e-6)) << x;
      EXPECT_TRUE(beads.any_within(Vec3(x, side * 0.35, 0.75), 0.05 + slack)) << x;
    }
  EXPECT_FALSE(beads.any_within(Vec3(10.5, 0, 0.8), 0.3 - 1e-6));
  EXPECT_TRUE(beads.any_within(Vec3(10.5, 0, 0.8), 0.3 + slack));
  EXPECT_TRUE(beads.any_within(Vec3(5, 0, 0.8), 1e-9)) << "a point inside it";
}

// A bead under an axis tilted 57° across the path (the demo mushroom's cap under the rise):
// the verifier's box rises on one side to its top long edge, half the width out along
// axis × path, 0.42 mm above a 1 mm bead's tip; the balls hold that edge (they rounded it off
// by 0.41 τ/2 before, and the path missed contacts the verifier found there) and bulge no
// more than 0.21 τ/2 beyond it.
TEST(PrintedBeads, ATiltedBeadsTopEdgeIsHeld) {
  path::Stroke s = straight(0, 10, 0, 1, 0.6);
  const Vec3 axis(0, std::sin(57 * kDeg), std::cos(57 * kDeg));
  for (auto& a : s.axes) a = axis;
  path::PrintedBeads beads;
  beads.add(s, 1.0);
  const Vec3 across = axis.cross(Vec3::UnitX());
  for (double x = 0.5; x <= 9.5; x += 0.25)
    for (const double side : {-1.0, 1.0}) {
      const Vec3 edge = Vec3(x, 0, 1) + side * 0.5 * across;
      EXPECT_TRUE(beads.any_within(edge, 0.03)) << x << " " << side;  // (the balls' 0.03 mm dip between)
      const Vec3 out = (side * across + axis).normalized();  // outwards from the edge, between side and top
      EXPECT_FALSE(beads.any_within(edge + 0.21 * 0.3 * out, 1e-3)) << x << " " << side;
    }
  EXPECT_GT(std::abs(across.z()), 0.8);  // the edge 0.42 mm above the tip on one side
}

// The nozzle cone (30°, eroded by 0.25 mm: radius 0.5 - 0.29 + h tan 30° at h up the axis)
// upright at the origin beside an earlier stroke of the same patch 5 mm higher and 3 mm away
// (a steep layer): the cone reaches 3.1 mm out at that height, so the bead is hit; 4 mm away
// it is clear. Without the patch's beads, nothing is printed and the head is clear: what the
// path stage checked before the current pass's strokes counted.
TEST(PrintedBeads, TheHeadClearsTheCurrentPassesEarlierStrokes) {
  ConeClearance c;
  path::HeadClearance& clearance = c.clearance;
  const Vec3 tip(0, 0, 1);
  EXPECT_EQ(clearance.check(tip, Vec3::UnitZ()), path::HeadHit::none);
  const double reach = 0.5 + 5.2 * std::tan(30 * kDeg) - 0.25 / std::cos(30 * kDeg);  // at the bead's top, 5.2 mm up
  ASSERT_GT(reach, 3.0 - 0.25);
  ASSERT_LT(reach, 4.0 - 0.25);
  for (const double away : {3.0, 4.0}) {
    path::PrintedBeads beads;
    beads.add(straight(-5, 5, away, 6.2, 0.4), 0.5);
    clearance.set_printed(&beads);
    EXPECT_EQ(clearance.check(tip, Vec3::UnitZ()), away == 3.0 ? path::HeadHit::material : path::HeadHit::none) << away;
    // Leaning away from the bead by 20° clears it at 3 mm.
    EXPECT_EQ(clearance.check(tip, Vec3(0, -std::sin(20 * kDeg), std::cos(20 * kDeg))), path::HeadHit::none) << away;
  }
}

// The stroke being planned against its own beads: the same bead 5 mm above the tip and 3 mm
// away, laid from x = -5 (path length 0) to 5 (10 mm). The upright cone reaches it where
// |x| < 1.66 at that height; a point is checked against what was laid more than s_d = 0.5 mm of
// path before it: nothing yet, the bead up to x = -2 (clear), up to x = 0 (a hit), all of it.
TEST(PrintedBeads, AStrokeClearsItsOwnBeadsLaidBeforeThePoint) {
  ConeClearance c;
  path::HeadClearance& clearance = c.clearance;
  path::PrintedBeads own;
  own.add(straight(-5, 5, 3, 6.2, 0.4), 0.5);
  clearance.set_own(&own, 0.5);
  const Vec3 tip(0, 0, 1);
  const std::pair<double, path::HeadHit> cases[] = {
      {0.4, path::HeadHit::none}, {3.5, path::HeadHit::none}, {5.5, path::HeadHit::material}, {10.6, path::HeadHit::material}};
  for (const auto& [arc, want] : cases) {
    clearance.at_arc(arc);
    EXPECT_EQ(clearance.check(tip, Vec3::UnitZ()), want) << "at path length " << arc;
  }
  clearance.set_own(nullptr, 0);
  EXPECT_EQ(clearance.check(tip, Vec3::UnitZ()), path::HeadHit::none);
}

// Between two points: a bead 8 mm straight above the tip is in the upright cone but 60° off
// either axis leaning ±60° about y (beyond the half-angle 30°), so both end poses are clear and
// the head turning from one to the other passes upright through it: check_between finds it at
// the poses between; two points both leaning +60° are clear between too.
TEST(PrintedBeads, TheHeadTurningBetweenTwoClearPosesSweepsThroughABead) {
  ConeClearance c;
  path::PrintedBeads above;
  above.add(straight(-0.5, 0.5, 0, 9, 0.4), 0.5);
  c.clearance.set_printed(&above);
  const Vec3 left(-std::sin(60 * kDeg), 0, std::cos(60 * kDeg)), right(std::sin(60 * kDeg), 0, std::cos(60 * kDeg));
  const std::vector<Vec3> tips{Vec3(0, -0.15, 1), Vec3(0, 0.15, 1)};
  EXPECT_EQ(c.clearance.check(tips[0], left), path::HeadHit::none);
  EXPECT_EQ(c.clearance.check(tips[1], right), path::HeadHit::none);
  EXPECT_EQ(c.clearance.check(Vec3(0, 0, 1), Vec3::UnitZ()), path::HeadHit::material);
  EXPECT_EQ(c.clearance.check_between(c.clearance.motion(tips, {left, right}, {}), 1), path::HeadHit::material);
  EXPECT_EQ(c.clearance.check_between(c.clearance.motion(tips, {right, right}, {}), 1), path::HeadHit::none);
}
