// Machine G-code for a tilting-rotary table (stages/post/machine_gcode.h): G93 and compensated
// G94 feeds of known moves, subdivision keeping the tip on the segment, a pose beyond a limit
// named by layer and move, and the forward-kinematics replay of a whole dome.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "error.h"
#include "gstar_code.h"
#include "machine_gcode.h"
#include "post_fixtures.h"
#include "travel.h"

using namespace isolayer;
using namespace isolayer::post;
using namespace isolayer::test;
using Vec3 = Eigen::Vector3d;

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
