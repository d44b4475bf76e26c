#pragma once
// From the path stage's strokes to the G*-code's moves (Section 3; process plan Step 3):
// patches in strictly increasing print position, patches of one position in the order that
// keeps travels short; E accumulated from each point's ΔE (Eq. 12); and between two strokes
// a travel that retracts the filament, lifts along the nozzle axis, moves clear of the
// printed part, comes down along the new axis and unretracts. Every transit is checked
// against what has been printed (grown patch by patch: the printed part's per-surface AABB
// trees, or with post.travel_queries = "grid" its distance grid as well; the same exact
// distances) and lifted higher where it would come closer than the clearance.
#include <optional>
#include <vector>

#include "kinematics.h"
#include "machine.h"
#include "printhead.h"
#include "process_defaults.h"

#include "gstar_code.h"
#include "travel_search.h"
#include "mesh.h"
#include "path/toolpath.h"

namespace isolayer::post {

struct TravelOptions {
  double print_feed = 1200;    // tip speed while printing, mm/min
  double retract_mm = 1.0;     // filament pulled back for a travel
  double retract_feed = 2400;  // filament speed of retracting, mm/min
  double lift_mm = 2.0;        // first lift along the nozzle axis
  double max_lift_mm = 32.0;   // lifts double up to this; beyond, the travel goes over the top
  double clearance_mm = 1.0;   // smallest distance a transit keeps from printed material
  double bead_width = process_defaults::step_over_mm;  // s_d (process.step_over_mm), mm: strand width of the sub-layer passes (Fig. 18)
  double voxel_mm = 1.0;       // mm, of the travel-check grid (use_grid; coarser than the slice stage's; distances stay exact)
  // The printed part's per-surface AABB trees alone answer the checks (a travel samples few
  // points per patch, so building each patch's narrow band would cost more than it saves);
  // true: the distance grid as well. Both give the same exact distances.
  bool use_grid = false;
  double sample_mm = 0.5;      // mm, spacing of the checked points along a transit (min(voxel_mm, clearance_mm) / 2); below 2 clearances, a
                               // transit through a surface has a sample within half a spacing of it
  RouteSearchOptions search;   // for the transits that no lift and not the route over the top clears
  // The machine's printhead: every leg of a route (beyond the first lift_mm of lift and
  // descent) is also checked with the whole head, swept at sweep_tolerance (printhead.h),
  // against the printed part and the plate; none: the tip alone.
  std::optional<machine::HeadChecker> head;
  machine::BuildPlate plate;
  double sweep_tolerance = 0.25;  // mm (machine.sweep_tolerance_mm)
  // The table the machine file is written for: the head is then checked in the orientation its
  // rotary solution gives (kinematics.h, the same solution write_machine_gcode takes), along
  // each leg as the controller moves its joints; each stroke is printed in the solution
  // machine::stroke_solution gives from the path stage's verdicts (Stroke::clear_branches), the
  // function the path stage chose its axes by. None: the swept head.
  std::optional<machine::MachineOptions> table;
};

// A travel for which no clear route was found: it goes over the top regardless.
struct UnresolvedTravel {
  std::size_t travel = 0;   // 0-based, in print order
  LayerMark layer;          // of the pass the travel leads into
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();  // stroke end and next stroke start
};

struct TravelStats {
  std::size_t strokes = 0, travels = 0;
  std::size_t lifted_higher = 0;   // travels that needed more than lift_mm
  std::size_t over_the_top = 0;    // travels routed above everything printed
  std::size_t searched = 0;        // travels routed by the free-space search
  std::size_t search_expanded = 0; // lattice nodes the searches expanded, in all
  std::size_t unresolved = 0;      // travels for which no clear route was found (reported, counted)
  std::size_t head_poses = 0;      // head poses checked along the routes tried
  std::size_t branch_changes = 0;  // strokes started on the other rotary solution than the nearest, for clearance
  std::size_t branch_conflicts = 0;  // points printed in a solution path's verdicts do not mark clear (machine::stroke_solution)
  // Print moves over which the rotary axis turns by more than half a turn: the table has wound
  // up to its rotary limit and the solution's turn within the limits is a full turn away, so
  // the head spins about its axis while printing (neither the path stage nor the travels
  // check that; the verifier's oriented head does).
  std::size_t rotary_wraps = 0;
  std::size_t unwound = 0;         // travels on which the table unwinds whole turns (MovePlan::turns)
  std::vector<UnresolvedTravel> unresolved_travels;
  double max_lift_mm = 0;
  double print_length_mm = 0, travel_length_mm = 0;
  double filament_mm = 0;          // E at the end
};

struct MovePlan {
  std::vector<Move> moves;
  TravelStats stats;
  // Per pose (travel and print moves, in order), the rotary solution the machine file takes
  // (write_machine_gcode's `branches`): a stroke's points as machine::stroke_solution gives them
  // (nearest where the rotary angle is held), its travel's on the way nearest.
  std::vector<machine::Branch> branches;
  // Per pose, the whole turns the rotary axis makes on the way to it (machine::turned): on the
  // first leg across of a travel whose next stroke would otherwise wind the table past its
  // rotary limits (machine::unwinding_turns), else 0.
  std::vector<int> turns;
};

// `patch_meshes[p]` is layer patch p of slice.h5 (the surface its passes print); the base
// plane z = 0 counts as printed from the start. Throws InputError for a pass whose patch is
// not in `patch_meshes` or a stroke whose arrays disagree in length.
MovePlan plan_moves(const path::Toolpath& toolpath, const std::vector<TriangleMesh>& patch_meshes,
                    const TravelOptions& options);

}  // namespace isolayer::post
