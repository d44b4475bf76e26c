#pragma once
// Tilting-rotary table kinematics for 5-axis machines: the nozzle is fixed and vertical (its
// axis is the machine's +Z), the part sits on a table that turns about its own Z axis (C) and
// tilts about the machine's Y (B-C tables) or X axis (A-C tables). The G*-code gives the tip
// and nozzle axis in the part frame; the machine needs X Y Z (the tip in the machine frame)
// and the two table angles that turn the part's nozzle axis onto +Z.
#include <Eigen/Core>
#include <optional>
#include <string>

namespace isolayer::post {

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

// Where the linear axes must put the tip when the table stands at `tilt` and `rotary` (the
// controller's values) for the part-frame tip `tip`.
Eigen::Vector3d machine_tip(const Eigen::Vector3d& tip, double tilt, double rotary, const MachineOptions& machine);

struct InverseResult {
  std::optional<JointPose> joints;  // nullopt: no solution within the limits
  std::string problem;              // why not, naming the axis and its limits
  bool singular = false;            // the rotary axis was held (within singular_angle of vertical)
};

// The joint values for a pose. Of the two solutions (tilt θ or -θ, rotary half a turn apart)
// it picks the one nearer `previous` (continuous motion), the rotary angle unwrapped to the
// turn nearest its previous value; within singular_angle of vertical it holds the previous
// rotary angle.
InverseResult inverse_kinematics(const ToolPose& pose, const std::optional<JointPose>& previous,
                                 const MachineOptions& machine);

}  // namespace isolayer::post
