#pragma once
// Tilting-rotary table kinematics for 5-axis machines: the nozzle is fixed and vertical (its
// axis is the machine's +Z), the part sits on a table that turns about its own Z axis (C) and
// tilts about the machine's Y (B-C tables) or X axis (A-C tables). The G*-code gives the tip
// and nozzle axis in the part frame; the machine needs X Y Z (the tip in the machine frame)
// and the two table angles that turn the part's nozzle axis onto +Z.
//
// The one home of the table's rotary solution (issue 15): post writes the machine file with
// it, and the path stage, post's travels and the verifier take the head's orientation from it,
// so that what they check is what the machine does. The printhead's tool frame (printhead.h)
// is fixed to the machine: its z is the machine's +Z (the nozzle axis), its x the machine's +X.
// Seen from the part, the head's x axis is therefore R^T X for the table's rotation R: the
// nozzle axis alone does not fix it, the rotary solution does. The two solutions of an axis
// (physical tilt +θ or -θ, the rotary angle half a turn apart) turn the head half a turn
// about the axis; within singular_angle of vertical the rotary angle is held, and the head's
// turn is whatever the held angle gives.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "printhead.h"

namespace isolayer::machine {

struct TableAxes;

enum class TableKind { BC, AC };

struct MachineOptions {
  TableKind kind = TableKind::BC;
  // Points on the axes, in the part frame at the zero pose (the part's base plane is z = 0 on
  // the table, its origin on the C axis unless rotary_center says otherwise): the tilt axis
  // runs through tilt_center along Y (B-C) or X (A-C), the rotary axis through rotary_center
  // along the table's Z.
  Eigen::Vector3d tilt_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotary_center = Eigen::Vector3d::Zero();
  std::string letters = "XYZBC";  // X Y Z, tilt, rotary, as the controller names them
  // Limits on the values the controller sees (after the direction signs), rad and mm: those
  // of machine.tilt_limits_deg (±120°), machine.rotary_limits_deg (±36000°) and
  // machine.linear_limits_mm (±1000 mm).
  double tilt_min = -2.0943951023931953, tilt_max = 2.0943951023931953;
  double rotary_min = -628.31853071795865, rotary_max = 628.31853071795865;
  Eigen::Vector3d linear_min = Eigen::Vector3d::Constant(-1000), linear_max = Eigen::Vector3d::Constant(1000);
  int tilt_direction = 1, rotary_direction = 1;  // +1, or -1 where the machine turns the other way
  // Within this angle of vertical the rotary axis is held (its angle is ill-defined there and
  // would spin): the axis is then reproduced to within this angle.
  double singular_angle = 0.017453292519943295;  // rad: 1° (machine.singular_deg)
};

// The table of the machine's one description ([machine], machine.h), in radians.
// @note table.kinematics is "bc" or "ac" (a table of kinematics "none" has no solution to give)
MachineOptions table_options(const TableAxes& table);

// What the controller is told: linear axes (mm) and the tilt and rotary values (rad, signs
// of the directions applied).
struct JointPose {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
  double tilt = 0, rotary = 0;
};

struct ToolPose {
  Eigen::Vector3d tip;   // part frame, mm
  Eigen::Vector3d axis;  // unit nozzle axis, part frame
};

// Joint values to tip and axis in the part frame.
ToolPose forward_kinematics(const JointPose& joints, const MachineOptions& machine);

// The head's full pose in the part frame at these joints: tip and axis as forward_kinematics,
// and the tool frame's x axis (the machine's +X seen from the part).
HeadPose head_pose(const JointPose& joints, const MachineOptions& machine);

// Where the linear axes must put the tip when the table stands at `tilt` and `rotary` (the
// controller's values) for the part-frame tip `tip`.
Eigen::Vector3d machine_tip(const Eigen::Vector3d& tip, double tilt, double rotary, const MachineOptions& machine);

// Which of an axis's two solutions: the one whose physical tilt (the controller's value times
// tilt_direction) is >= 0 (positive) or < 0 (negative); nearest: the one nearer the previous
// joints (continuous motion), as post writes by default.
enum class Branch : std::uint8_t { nearest = 0, positive = 1, negative = 2 };

// The branch a solution lies on.
Branch branch_of(const JointPose& joints, const MachineOptions& machine);

struct InverseResult {
  std::optional<JointPose> joints;  // nullopt: no solution within the limits
  std::string problem;              // why not, naming the axis and its limits
  bool singular = false;            // the rotary axis was held (within singular_angle of vertical)
};

// The joint values for a pose: the machine's rotary solution, one pose at a time. Of the two
// solutions (tilt θ or -θ, rotary half a turn apart) it picks the one `branch` names, or with
// Branch::nearest the one nearer `previous` (continuous motion); the rotary angle is unwrapped
// to the turn nearest its previous value. Within singular_angle of vertical it holds the
// previous rotary angle, or with a branch named the angle half a turn from it where that gives
// the tilt the branch's sign (the same half turn of the head about its axis).
InverseResult inverse_kinematics(const ToolPose& pose, const std::optional<JointPose>& previous,
                                 const MachineOptions& machine, Branch branch = Branch::nearest);

// The poses of a stroke or route: tip i with axis i made unit.
std::vector<ToolPose> tool_poses(const std::vector<Eigen::Vector3d>& tips, const std::vector<Eigen::Vector3d>& axes);

// `previous` with the rotary axis `turns` whole turns further (the same pose of the table):
// inverse_kinematics from it unwraps the rotary angle near there, so that the motion to the
// next pose makes those turns on the way (unwinding the table away from its rotary limit).
JointPose turned(const JointPose& previous, int turns);

// The machine's solution along a sequence of poses, as post writes it: inverse_kinematics
// pose after pose from `previous` (the joints before the first), the branch of pose k as
// `branches[k]` names it (empty: all nearest), the rotary axis turning `turns[k]` whole turns
// on the way to pose k (turned(); empty: none), and the head's full pose at each (head_pose).
// Stops at the first pose without a solution (`problem` names it, `failed` is its index).
struct TableMotion {
  std::vector<JointPose> joints;
  std::vector<HeadPose> poses;
  std::size_t singular = 0;               // poses where the rotary axis was held
  std::optional<std::size_t> failed;      // the first pose without a solution
  std::string problem;
};
TableMotion table_motion(const std::vector<ToolPose>& poses, const std::optional<JointPose>& previous,
                         const MachineOptions& machine, const std::vector<Branch>& branches = {},
                         const std::vector<int>& turns = {});

// The whole turns the rotary axis must make before a sequence of poses (a stroke) so that,
// printed by continuity from there (table_motion from `previous` with `branches`), its rotary
// angle stays within the machine's limits throughout: 0 where it does already, else the
// fewest turns back towards the middle of the range. 0 also where no number of turns fits (the
// stroke itself turns the table further than its range; post counts the wraps that follow)
// or the poses have no solution.
int unwinding_turns(const std::vector<ToolPose>& poses, const std::optional<JointPose>& previous,
                    const MachineOptions& machine, const std::vector<Branch>& branches = {});

// The rotary solution a stroke is printed in (issue 15), decided here alone so that the path
// stage (which keeps the head clear in it) and post (which writes it) agree by construction. A
// stroke never changes solution on the way (that is a half turn of the table while printing):
// it starts on one of the two solutions at its first pose outside the singular zone and goes
// on by continuity (table_motion, nearest); before that pose the rotary angle is held at that
// pose's angle. It is independent of the joints before the stroke (which the path stage cannot
// know): post makes the travel bring the table there. Of the two starts, the one whose
// solutions `clear` marks clear at the most poses; on a tie `prefer` (post: the start nearer
// its joints, the table's shortest motion; the path stage: positive), so that where the
// solutions tie with every pose clear either start keeps what the path stage checked.
// @param axes  unit nozzle axes (part frame), one per pose
// @param clear per pose, Stroke::clear_branches: bit 0 the positive solution's head clear, bit 1
//              the negative's (within the singular zone, where the swept head was checked, any
//              bit: clear); empty: every pose clear
// @param prefer positive or negative (nearest: positive)
struct StrokeSolution {
  std::vector<Branch> branches;  // per pose: positive or negative; nearest within singular_angle of vertical (held)
  std::size_t unclear = 0;       // poses whose solution `clear` does not mark clear
  bool solved = false;           // false: neither start is within the tilt limits (all nearest)
};
StrokeSolution stroke_solution(const std::vector<Eigen::Vector3d>& axes, const std::vector<std::uint8_t>& clear,
                               const MachineOptions& machine, Branch prefer = Branch::positive);

// Whether `clear` (Stroke::clear_branches' bits) marks the head clear in solution `branch`
// (nearest: within the singular zone, either bit).
bool clear_in(std::uint8_t clear, Branch branch);

// Within singular_angle of vertical: the rotary angle is held there.
bool singular_axis(const Eigen::Vector3d& axis, const MachineOptions& machine);

// The tool frame's x axis (part frame) of the solution on `branch` (positive or negative) for
// the unit nozzle axis `axis`, independent of any previous pose; nullopt within
// singular_angle of vertical (the held rotary angle decides there) or where that solution's
// tilt is beyond the limits.
std::optional<Eigen::Vector3d> branch_x_axis(const Eigen::Vector3d& axis, Branch branch, const MachineOptions& machine);

// The head's pose a fraction s of the way from joints a to b, as the controller moves: the
// joints linearly, the tip (which post keeps within post.tolerance_mm of the straight
// segment) on the straight segment from tip_a to tip_b.
HeadPose table_between(const Eigen::Vector3d& tip_a, const Eigen::Vector3d& tip_b, const JointPose& a, const JointPose& b,
                       double s, const MachineOptions& machine);

// A bound on the angle the head turns through while the joints move linearly from a to b,
// rad: |Δtilt| + |Δrotary| (the table's angular velocity is the sum of its two axes').
double table_turn(const JointPose& a, const JointPose& b);

}  // namespace isolayer::machine
