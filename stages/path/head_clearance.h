#pragma once
// Whether the printhead, at a nozzle pose, stays clear of the material printed before the
// layer patch being planned (the paper's first named limitation, Section 5, Fig. 28(a): local
// interference) and of the build plate: the machine's head (common/machine/printhead.h: its
// solids in the orientations the table's rotary solutions give, or swept about the axis where
// none is known, eroded by the collision tolerance, covered by pieces refined until clear or a
// hit) against these obstacles.
//
// The printed material is the union of the printed layers' top surfaces (slice.h5's final layer
// meshes, one exact triangle hierarchy each, common/printed_part): material lies between
// stacked layer surfaces at most τ_u apart, so a solid none of whose points is near a printed
// surface, and that is not wholly inside one layer, holds none. "Clear" is exact; a hit means
// a printed surface or the plate within the checker's resolution of the eroded head.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <cstdint>
#include <vector>

#include "kinematics.h"
#include "machine.h"
#include "printed_beads.h"
#include "printhead.h"
#include "surface_trees.h"

namespace isolayer::path {

using machine::HeadHit;

// What the head's check at one axis found: which of the table's rotary solutions keep it clear
// (bit 0 the positive tilt's, bit 1 the negative's; Stroke::clear_branches) and, where none
// does, what the first one's deciding piece met.
struct BranchClearance {
  std::uint8_t clear = 0;
  HeadHit hit = HeadHit::none;
};

// The printed surfaces one layer patch's head must clear (those printed before it), the beads
// the patch has printed so far (set_printed) and the plate.
//
// Where the branch post will take is not known yet (it chooses one per stroke, kinematics.h), an
// axis is clear when the head is clear in the orientation of either of the table's two
// solutions for it; both are checked, since post needs to know which. The swept head (every
// turn about the axis) is checked first: where it is clear, so are both (the common case, one
// check). Within machine.singular_deg of vertical, and without a table (kinematics none),
// only the swept head is checked: the held rotary angle (or nothing) decides the turn there.
class HeadClearance {
 public:
  // @param before  the hierarchies of the surfaces printed before the patch (not owned: they
  //                must outlive this object), in any order
  // @param checker the machine's head check (not owned)
  // @param plate   the build plate (part frame, its top at z = 0)
  // @param table   the machine's table (not owned; nullptr: none, the swept head only)
  HeadClearance(std::vector<const part::TriangleHierarchy*> before, const machine::HeadChecker& checker,
                const machine::BuildPlate& plate, const machine::MachineOptions* table = nullptr);

  // Whether the head at `tip` (mm, part frame) with unit `axis` (from the tip up the nozzle)
  // stays clear in some solution's orientation, and where not, what the deciding piece met.
  // @note one object is not to be shared between threads (check() keeps scratch space and a
  // query count); plan_patch makes one per layer patch.
  // The solutions are tried one after the other (not the swept head first: where this is
  // asked, for the axes tried instead of a colliding one, the swept head mostly hits).
  // With `branch` positive or negative: in that solution's orientation only (the swept head
  // near vertical or without a table); nearest: either, as above.
  HeadHit check(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis, machine::Branch branch = machine::Branch::nearest) const;

  // The solution each point of a stroke with these axes is printed in: machine::stroke_solution,
  // the one function post takes it from too (with its own tie-break, see there), so a stroke's
  // axes must be clear in these. Empty branches without a table.
  machine::StrokeSolution stroke_solution(const std::vector<Eigen::Vector3d>& axes, const std::vector<std::uint8_t>& clear) const;

  // Which solutions keep the head clear at this pose (see above).
  BranchClearance branches(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis) const;

  // The head's poses along a stroke as the machine prints it: with a table, each point's
  // orientation in its solution (table_motion with `solutions`, machine::stroke_solution's)
  // and the joints; without, the swept head (no orientation).
  struct StrokeMotion {
    std::vector<machine::HeadPose> poses;
    std::vector<machine::JointPose> joints;  // empty without a table (or where it has no solution)
  };
  StrokeMotion motion(const std::vector<Eigen::Vector3d>& tips, const std::vector<Eigen::Vector3d>& axes,
                      const std::vector<machine::Branch>& solutions) const;

  // Whether the head stays clear between points i-1 and i of `m` (the ends not checked again):
  // at the poses the verifier checks too (HeadChecker::sweep_steps for `sweep_tolerance`; the
  // controller's interpolation of the joints with a table, table_between, else interpolate).
  // The own stroke's beads count as laid up to the path length at_arc() gave last. Within the
  // singular zone (either end held near vertical, its turn decided by post) the swept head.
  HeadHit check_between(const StrokeMotion& m, std::size_t i) const;

  // mm: the sweep between points checked at poses no head point moves more than twice this
  // between (machine.sweep_tolerance_mm, whose default this is until path's main sets it).
  void set_sweep_tolerance(double mm) { sweep_tolerance_ = mm; }
  // rad: check_between is skipped by clear_stroke_axes between two points whose axes it kept
  // turning less than this (path.sweep_quiet_turn_deg; plan_patch sets it).
  void set_quiet_turn(double rad) { quiet_turn_ = rad; }
  double quiet_turn() const { return quiet_turn_; }

  // The beads the patch has printed so far (not owned; nullptr: none), checked beside the
  // surfaces printed before it: plan_patch adds each stroke once its axes are final.
  void set_printed(const PrintedBeads* beads) { printed_ = beads; }

  // The stroke being planned, as beads (not owned; nullptr: none): a point is checked against
  // its beads laid more than `laying` (mm of path, s_d: the bead being laid, as the verifier
  // leaves it out) before the point, at_arc() telling where the point is.
  void set_own(const PrintedBeads* stroke, double laying) { own_ = stroke, laying_ = laying; }
  // The path length of the point checked next along the stroke set_own gave, mm.
  void at_arc(double arc) const { own_up_to_ = arc - laying_; }

  // Bounded triangle and plate queries check() has made so far (the cost figure of the report).
  std::size_t queries() const { return queries_; }

 private:
  class Near;
  std::vector<const part::TriangleHierarchy*> before_;
  HeadHit check_pose(const machine::HeadPose& pose) const;
  // The x axes of the two solutions' orientations (positive, negative); none without a table,
  // near vertical or beyond the tilt limits.
  std::array<std::optional<Eigen::Vector3d>, 2> solution_axes(const Eigen::Vector3d& axis) const;
  const machine::HeadChecker* checker_;
  machine::BuildPlate plate_;
  const machine::MachineOptions* table_;
  const PrintedBeads* printed_ = nullptr;
  const PrintedBeads* own_ = nullptr;
  double laying_ = 0;
  mutable double own_up_to_ = -1;
  double sweep_tolerance_ = 0.25;
  double quiet_turn_ = 0;  // at_arc's: the own stroke's beads laid up to here count
  mutable std::size_t queries_ = 0;
  mutable std::vector<const part::TriangleHierarchy*> near_;  // scratch: surfaces within reach of one pose
};

}  // namespace isolayer::path
