// The head in the orientation the machine gives it (issue 15): the table's rotary solution
// (common/machine/kinematics.h) fixes the head's turn about its axis, the two solutions of an
// axis turn it half a turn, and the oriented head (the block a box beside the axis) is checked
// instead of the head swept about the axis wherever that orientation is known: with analytic
// answers for a wall beside the block, the table's interpolation between two poses, and post
// starting a stroke on the solution the path stage found clear.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "gstar_code.h"
#include "head_clearance.h"
#include "kinematics.h"
#include "machine_gcode.h"
#include "obstacles.h"
#include "post_fixtures.h"
#include "printhead.h"
#include "shapes.h"
#include "surface_trees.h"
#include "travel.h"

using namespace isolayer;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The axis tilted by `tilt` from +Z towards +X.
Vec3 leaning(double tilt) { return {std::sin(tilt), 0, std::cos(tilt)}; }

// Material is everything behind a plane: the points p with (p - origin)·normal <= 0.
class HalfSpace final : public machine::Obstacles {
 public:
  HalfSpace(const Vec3& origin, const Vec3& normal) : origin_(origin), normal_(normal.normalized()) {}
  machine::HeadHit within(const Vec3& c, double r) const override {
    return (c - origin_).dot(normal_) - r < 0 ? machine::HeadHit::material : machine::HeadHit::none;
  }

 private:
  Vec3 origin_, normal_;
};

using test::PointObstacle;

const machine::HeadChecker kHead(machine::Printhead{}, machine::HeadCheckOptions{});

machine::MachineOptions bc_table() {
  machine::MachineOptions m;
  m.tilt_min = -120 * kDeg, m.tilt_max = 120 * kDeg;
  return m;
}

}  // namespace

// The two solutions of an axis turn the head half a turn about it (B-C: (B, C) and (-B, C + π)
// differ by Rz(π) in the machine frame, so x- = -x+), and the x axis branch_x_axis gives is the
// one forward kinematics gives at the solved joints; within the singular zone there is none.
TEST(Orientation, TheTwoSolutionsTurnTheHeadHalfATurnAboutTheAxis) {
  for (const machine::TableKind kind : {machine::TableKind::BC, machine::TableKind::AC}) {
    machine::MachineOptions m = bc_table();
    m.kind = kind;
    for (const double tilt : {5.0, 20.0, 75.0})
      for (const double azimuth : {0.0, 40.0, 200.0}) {
        SCOPED_TRACE(::testing::Message() << tilt << "° " << azimuth << "°");
        const Vec3 a(std::sin(tilt * kDeg) * std::cos(azimuth * kDeg), std::sin(tilt * kDeg) * std::sin(azimuth * kDeg),
                     std::cos(tilt * kDeg));
        const auto xp = machine::branch_x_axis(a, machine::Branch::positive, m);
        const auto xn = machine::branch_x_axis(a, machine::Branch::negative, m);
        ASSERT_TRUE(xp && xn);
        EXPECT_NEAR(xp->dot(a), 0, 1e-12);
        EXPECT_NEAR(xp->norm(), 1, 1e-12);
        EXPECT_LT((*xn + *xp).norm(), 1e-12);
        const auto r = machine::inverse_kinematics({Vec3(1, 2, 3), a}, std::nullopt, m, machine::Branch::negative);
        ASSERT_TRUE(r.joints);
        EXPECT_EQ(machine::branch_of(*r.joints, m), machine::Branch::negative);
        const machine::HeadPose pose = machine::head_pose(*r.joints, m);
        EXPECT_LT((pose.axis - a).norm(), 1e-12);
        EXPECT_LT((*pose.x - *xn).norm(), 1e-12);
      }
    EXPECT_FALSE(machine::branch_x_axis(leaning(0.5 * kDeg), machine::Branch::positive, m));
  }
}

// The default head (block 20 x 12 x 10 mm centred 4 mm along the tool's +x, 10-20 mm up; the
// carriage 11.5 mm about the axis) beside a wall 12 mm behind the tip along -x: swept about the
// axis, the block reaches 15.23 - 0.25 mm all round and hits it; oriented with its x towards
// +x, the block's back face is 6 - 0.25 mm behind the axis and the carriage's 11.25 mm, clear;
// turned half a turn (the other solution), the block's far face is 14 - 0.25 mm behind: a hit.
// Leaning 20°, the same with the frames branch_x_axis gives, and through the path stage's
// check (HeadClearance) against a printed wall surface: only the positive solution is clear.
TEST(Orientation, AHeaterBlockBesideAWallClearsOnOneSolutionAndNotSweptOrHalfTurned) {
  const Vec3 tip(0, 0, 30);
  {
    const HalfSpace wall(tip - 12 * Vec3::UnitX(), Vec3::UnitX());
    EXPECT_EQ(kHead.check({tip, Vec3::UnitZ(), std::nullopt}, wall), machine::HeadHit::material);
    EXPECT_EQ(kHead.check({tip, Vec3::UnitZ(), Vec3::UnitX()}, wall), machine::HeadHit::none);
    EXPECT_EQ(kHead.check({tip, Vec3::UnitZ(), -Vec3::UnitX()}, wall), machine::HeadHit::material);
    // The bracket: 13.75 behind the axis is the eroded block's face: a wall 0.05 mm inside it
    // hits; one 0.5 mm beyond it is clear (closer, a face this large grazing a wall takes more
    // than max_pieces pieces and counts as a hit, HeadCheckOptions).
    const HalfSpace at_face(tip - 13.7 * Vec3::UnitX(), Vec3::UnitX()), past_face(tip - 14.25 * Vec3::UnitX(), Vec3::UnitX());
    EXPECT_EQ(kHead.check({tip, Vec3::UnitZ(), -Vec3::UnitX()}, at_face), machine::HeadHit::material);
    EXPECT_EQ(kHead.check({tip, Vec3::UnitZ(), -Vec3::UnitX()}, past_face), machine::HeadHit::none);
  }
  const machine::MachineOptions m = bc_table();
  const Vec3 a = leaning(20 * kDeg);
  const Vec3 xp = *machine::branch_x_axis(a, machine::Branch::positive, m);
  const HalfSpace wall(tip - 12 * xp, xp);
  EXPECT_EQ(kHead.check({tip, a, std::nullopt}, wall), machine::HeadHit::material);
  EXPECT_EQ(kHead.check({tip, a, xp}, wall), machine::HeadHit::none);
  EXPECT_EQ(kHead.check({tip, a, *machine::branch_x_axis(a, machine::Branch::negative, m)}, wall), machine::HeadHit::material);
  // The contains test the verifier uses agrees: a point 13 mm behind, 15 mm up the axis.
  const Vec3 behind = tip - 13 * xp + 15 * a;
  EXPECT_FALSE(kHead.at({tip, a, xp}).contains(behind));
  EXPECT_TRUE(kHead.at({tip, a, -xp}).contains(behind));
  EXPECT_TRUE(kHead.at({tip, a, std::nullopt}).contains(behind));

  // A printed wall: a disk of radius 40 in the plane 12 mm behind the tip, facing +x.
  TriangleMesh disk = test::disk(40, 20);
  const Eigen::Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), xp).toRotationMatrix();
  for (Eigen::Index v = 0; v < disk.V.rows(); ++v)
    disk.V.row(v) = (turn * Vec3(disk.V.row(v)) + tip - 12 * xp + 15 * a).transpose();
  const part::TriangleHierarchy surface(disk, 0);
  const machine::BuildPlate plate;
  const path::HeadClearance swept({&surface}, kHead, plate), oriented({&surface}, kHead, plate, &m);
  EXPECT_EQ(swept.check(tip, a), machine::HeadHit::material);
  const path::BranchClearance c = oriented.branches(tip, a);
  EXPECT_EQ(c.clear, 1) << "the positive solution only";
  EXPECT_EQ(c.hit, machine::HeadHit::none);
}

// The table turning from C = 0 to C = 180° with the axis vertical (B = 0) and the tip still:
// the block swings from +x through -y (at C = 90°, where x = Rz(-90°) X = -y) to -x. A point
// 13 mm off the axis along -y, 15 mm up, is outside the block at both ends (|y| <= 5.75 of the
// eroded block) and inside it halfway; sweep_steps with table_turn's bound (π) samples the
// move finely enough to find it, the two ends alone do not. Swept, both ends would hit.
TEST(Orientation, TheTableInterpolationCatchesAHitBothEndPosesMiss) {
  const machine::MachineOptions m = bc_table();
  machine::JointPose ja, jb;
  jb.rotary = std::numbers::pi;
  const Vec3 tip(0, 0, 50);
  ja.linear = machine::machine_tip(tip, ja.tilt, ja.rotary, m);
  jb.linear = machine::machine_tip(tip, jb.tilt, jb.rotary, m);
  const machine::HeadPose a = machine::head_pose(ja, m), b = machine::head_pose(jb, m);
  ASSERT_LT((a.tip - tip).norm(), 1e-9);
  ASSERT_LT((*b.x + Vec3::UnitX()).norm(), 1e-12);
  const PointObstacle point(tip + Vec3(0, -13, 15));
  EXPECT_EQ(kHead.check(a, point), machine::HeadHit::none);
  EXPECT_EQ(kHead.check(b, point), machine::HeadHit::none);
  EXPECT_EQ(kHead.check({a.tip, a.axis, std::nullopt}, point), machine::HeadHit::material);
  const machine::HeadPose mid = machine::table_between(tip, tip, ja, jb, 0.5, m);
  EXPECT_LT((*mid.x + Vec3::UnitY()).norm(), 1e-12);
  EXPECT_EQ(kHead.check(mid, point), machine::HeadHit::material);
  const int steps = kHead.sweep_steps(a, b, 0.25, machine::table_turn(ja, jb));
  EXPECT_EQ(steps, static_cast<int>(std::ceil(kHead.reach() * std::numbers::pi / 0.5)));
  int hits = 0;
  for (int s = 0; s <= steps; ++s) hits += kHead.check(machine::table_between(tip, tip, ja, jb, double(s) / steps, m), point) != machine::HeadHit::none;
  EXPECT_GT(hits, 0);
  // The axes' angle alone (0 here) would check the ends only.
  EXPECT_EQ(kHead.sweep_steps(a, b, 0.25), 1);
}

// Post starts each stroke on a solution the path stage found clear along it: a stroke leaning
// 20° whose points the path found clear on the positive solution only starts there (the
// nearest from the zero pose is the negative one), and the machine file keeps the stroke on it;
// found clear on both, the nearest is kept.
TEST(Orientation, PostStartsAStrokeOnTheSolutionClearAlongIt) {
  path::Stroke s;
  for (int i = 0; i <= 10; ++i) {
    s.positions.emplace_back(i, 0, 1);
    s.axes.push_back(leaning(20 * kDeg));
    s.thickness.push_back(0.5);
    s.extrusion.push_back(i ? 0.05 : 0.0);
    s.linked.push_back(false);
  }
  path::Toolpath tp;
  tp.passes.emplace_back();
  TriangleMesh flat;
  flat.V.resize(4, 3);
  flat.V << -2, -2, 1, 12, -2, 1, 12, 2, 1, -2, 2, 1;
  flat.F.resize(2, 3);
  flat.F << 0, 1, 2, 0, 2, 3;
  post::TravelOptions o;
  o.table = bc_table();
  const auto first_stroke_tilt = [&](std::uint8_t clear, post::MovePlan& plan) {
    s.clear_branches.assign(s.size(), clear);
    tp.passes.front().strokes = {s};
    plan = post::plan_moves(tp, {flat}, o);
    const std::vector<post::Move> moves = post::parse_gstar(post::write_gstar(plan.moves, {}), "print.gcode");
    post::MachineCodeOptions mo;
    mo.machine = *o.table;
    const post::MachineCode code = post::write_machine_gcode(moves, mo, {}, plan.branches);
    const auto joints = post::machine_joints(code.text, mo.machine);
    // Every print move of the stroke on one solution: the sign of its tilt.
    double lo = 1e9, hi = -1e9;
    for (const post::Move& mv : moves)
      if (mv.kind == post::Move::Kind::Print) lo = std::min(lo, joints.at(mv.line).tilt), hi = std::max(hi, joints.at(mv.line).tilt);
    EXPECT_GT(lo * hi, 0) << "one solution along the stroke";
    return lo;
  };
  // B-C: the axis leaning towards +x is B = -20°, C = 0 (the nearest to the zero pose) or
  // B = 20°, C = 180°. To the G*-code's rounding (its axis to 1e-6).
  post::MovePlan plan;
  EXPECT_NEAR(first_stroke_tilt(3, plan), -20 * kDeg, 1e-6);
  EXPECT_EQ(plan.stats.branch_changes, 0u);
  EXPECT_NEAR(first_stroke_tilt(1, plan), 20 * kDeg, 1e-6);
  EXPECT_EQ(plan.stats.branch_changes, 1u);
  EXPECT_EQ(plan.stats.branch_conflicts, 0u);
  EXPECT_NEAR(first_stroke_tilt(2, plan), -20 * kDeg, 1e-6);
  EXPECT_EQ(plan.stats.branch_changes, 0u);
}

// Near vertical the rotary angle is held; a branch asked for there holds it or half a turn from
// it, whichever gives the tilt that sign: the head turns half a turn about the axis.
TEST(Orientation, NearVerticalABranchHoldsTheRotaryAngleOrHalfATurnFromIt) {
  const machine::MachineOptions m = bc_table();
  machine::JointPose prev;
  prev.rotary = 30 * kDeg;
  const Vec3 a = leaning(0.5 * kDeg);  // within the singular 1°
  const auto nearest = machine::inverse_kinematics({Vec3::Zero(), a}, prev, m);
  ASSERT_TRUE(nearest.joints && nearest.singular);
  EXPECT_DOUBLE_EQ(nearest.joints->rotary, prev.rotary);
  const machine::Branch other =
      machine::branch_of(*nearest.joints, m) == machine::Branch::positive ? machine::Branch::negative : machine::Branch::positive;
  const auto flipped = machine::inverse_kinematics({Vec3::Zero(), a}, prev, m, other);
  ASSERT_TRUE(flipped.joints);
  EXPECT_EQ(machine::branch_of(*flipped.joints, m), other);
  EXPECT_NEAR(std::abs(flipped.joints->rotary - prev.rotary), std::numbers::pi, 1e-12);
  EXPECT_LT((*machine::head_pose(*flipped.joints, m).x + *machine::head_pose(*nearest.joints, m).x).norm(), 0.05);
  const auto same = machine::inverse_kinematics({Vec3::Zero(), a}, prev, m, machine::branch_of(*nearest.joints, m));
  EXPECT_DOUBLE_EQ(same.joints->rotary, prev.rotary);
}

// A stroke that starts near vertical (held rotary angle) and leans to 30°: stroke_solution,
// the one function path and post take a stroke's solution from, labels its points outside the
// singular zone on the start the verdicts mark clear, and post's machine file prints every
// such point on exactly that label (the sign of its tilt), starting from a table turned
// 100° away (the held start is the half turn nearest where the stroke leaves vertical).
TEST(Orientation, PostPrintsAStrokeOnTheSolutionStrokeSolutionGives) {
  const machine::MachineOptions m = bc_table();
  path::Stroke s;
  for (int i = 0; i <= 12; ++i) {
    s.positions.emplace_back(i, 0, 1);
    s.axes.push_back(leaning(i < 3 ? 0.0 : 2.5 * i * kDeg));
    s.thickness.push_back(0.5);
    s.extrusion.push_back(i ? 0.05 : 0.0);
    s.linked.push_back(false);
  }
  for (const std::uint8_t clear : {std::uint8_t(1), std::uint8_t(2)}) {
    s.clear_branches.assign(s.size(), clear);
    const machine::StrokeSolution sol = machine::stroke_solution(s.axes, s.clear_branches, m);
    ASSERT_TRUE(sol.solved);
    EXPECT_EQ(sol.unclear, 0u);
    const machine::Branch want = clear == 1 ? machine::Branch::positive : machine::Branch::negative;
    for (std::size_t i = 0; i < s.size(); ++i)
      EXPECT_EQ(sol.branches[i], machine::singular_axis(s.axes[i], m) ? machine::Branch::nearest : want) << i;

    // A first stroke leaning 100° around the rotary axis, then this one.
    path::Stroke first = s;
    for (auto& a : first.axes) a = Eigen::AngleAxisd(100 * kDeg, Vec3::UnitZ()) * leaning(40 * kDeg);
    for (auto& p : first.positions) p.y() += 5;
    first.clear_branches.assign(first.size(), 3);
    path::Toolpath tp;
    tp.passes.emplace_back();
    tp.passes.front().strokes = {first, s};
    const TriangleMesh flat = test::rectangle(-2, 14, -2, 8, 1);
    post::TravelOptions o;
    o.table = m;
    const post::MovePlan plan = post::plan_moves(tp, {flat}, o);
    const std::vector<post::Move> moves = post::parse_gstar(post::write_gstar(plan.moves, {}), "print.gcode");
    post::MachineCodeOptions mo;
    mo.machine = m;
    const auto joints = post::machine_joints(post::write_machine_gcode(moves, mo, {}, plan.branches).text, m);
    // The second stroke's print moves: the last 12.
    std::vector<const post::Move*> prints;
    for (const post::Move& mv : moves)
      if (mv.kind == post::Move::Kind::Print) prints.push_back(&mv);
    ASSERT_EQ(prints.size(), 24u);
    for (std::size_t i = 1; i < s.size(); ++i) {
      const post::Move& mv = *prints[12 + i - 1];
      if (machine::singular_axis(s.axes[i], m)) continue;
      EXPECT_EQ(machine::branch_of(joints.at(mv.line), m), want) << "point " << i;
    }
    EXPECT_EQ(plan.stats.branch_conflicts, 0u);
  }
}

// Rings printed one above the other with the axis leaning outwards wind the rotary axis a turn
// each. With the table's range ±400° the third ring would pass its limit: the travel before it
// unwinds the table whole turns (MovePlan::turns), so that no print move turns the table by
// half a turn or more (the head spinning while printing), every joint stays in its limits, and
// the machine file written without those turns is the one that wraps mid-stroke.
TEST(Orientation, TravelsUnwindTheTableSoNoStrokeWrapsAtTheRotaryLimit) {
  machine::MachineOptions m = bc_table();
  m.rotary_min = -400 * kDeg, m.rotary_max = 400 * kDeg;
  path::Toolpath tp;
  tp.passes.emplace_back();
  constexpr int kRings = 5, kPoints = 72;
  for (int r = 0; r < kRings; ++r) {
    path::Stroke s;
    for (int i = 0; i <= kPoints; ++i) {
      const double phi = 2 * std::numbers::pi * i / kPoints;
      const Vec3 radial(std::cos(phi), std::sin(phi), 0);
      s.positions.push_back(10 * radial + Vec3(0, 0, 1 + r));
      s.axes.push_back(std::sin(30 * kDeg) * radial + std::cos(30 * kDeg) * Vec3::UnitZ());
      s.thickness.push_back(0.5);
      s.extrusion.push_back(i ? 0.05 : 0.0);
      s.linked.push_back(false);
    }
    s.clear_branches.assign(s.size(), 3);
    tp.passes.front().strokes.push_back(s);
  }
  const TriangleMesh flat = test::rectangle(-20, 20, -20, 20, 1);
  post::TravelOptions o;
  o.table = m;
  const post::MovePlan plan = post::plan_moves(tp, {flat}, o);
  EXPECT_EQ(plan.stats.rotary_wraps, 0u);
  EXPECT_GE(plan.stats.unwound, std::size_t(kRings - 2));
  ASSERT_EQ(plan.turns.size(), plan.branches.size());

  const std::vector<post::Move> moves = post::parse_gstar(post::write_gstar(plan.moves, {}), "print.gcode");
  post::MachineCodeOptions mo;
  mo.machine = m;
  // The largest turn of the table over one print move, and whether every joint is in range.
  const auto worst_print_turn = [&](const std::vector<int>& turns) {
    const auto joints = post::machine_joints(post::write_machine_gcode(moves, mo, {}, plan.branches, turns).text, m);
    double worst = 0;
    const post::Move* last = nullptr;
    for (const post::Move& mv : moves) {
      if (mv.kind != post::Move::Kind::Print && mv.kind != post::Move::Kind::Travel) continue;
      const machine::JointPose& j = joints.at(mv.line);
      EXPECT_GE(j.rotary, m.rotary_min - 1e-9);
      EXPECT_LE(j.rotary, m.rotary_max + 1e-9);
      if (last && mv.kind == post::Move::Kind::Print) worst = std::max(worst, std::abs(j.rotary - joints.at(last->line).rotary));
      last = &mv;
    }
    return worst;
  };
  EXPECT_LT(worst_print_turn(plan.turns), 10 * kDeg) << "each print move turns the table by its 5° step";
  EXPECT_GT(worst_print_turn({}), std::numbers::pi) << "without the travels' turns a stroke wraps at the limit";
}
