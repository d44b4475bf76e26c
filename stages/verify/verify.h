#pragma once
// The verification stage's algorithm: a plan judged the way the printer will run it, from its
// G*-code and the part's mesh alone, never from the planner's internals. From bead samples along
// every print move (width s_d, thickness from the filament by Eq. 12) it measures
//  - the deposited volume against the part's volume;
//  - coverage: the share of the part's interior within reach of a bead;
//  - bead samples whose centre lies outside the part;
//  - unsupported bead edges: no bead box of an earlier `;LAYER:` block (nor the build plate)
//    meets the cone below the edge that the HT threshold of Eq. 1 allows about the nozzle axis
//    (half-angle acos(1 / HT): 48.2° for HT = 1.5), tested exactly against the boxes, and the
//    footprint area beyond the support (how far in from the edge support begins); the same test
//    on planar layers of thickness τ0 with a vertical nozzle for comparison;
//  - head collisions: the machine's printhead (common/machine/printhead.h) swept along every
//    print move and travel leg, checked at poses between which no point of it moves more than
//    twice machine.sweep_tolerance_mm, against the
//    material printed before the move (earlier blocks and the current block's samples but the
//    bead being laid) and the build plate: no collision deeper than the collision tolerance
//    plus the sweep tolerance (plus half a voxel's diagonal, since material is seen by voxel
//    centres, plus post.tolerance_mm by which the machine's tip may leave the straight move)
//    is missed. The head is oriented as the machine turns it: the table's joints at every
//    pose are read from the machine file post wrote (print.<kinematics>.gcode, by its N words),
//    not solved again, because post picks each stroke's rotary solution for clearance, which
//    the G*-code's axes alone do not say; between two poses the joints move linearly, as the
//    controller moves them. Without a machine file (machine.kinematics = none) the head is
//    swept about its axis.
// Volume, coverage and the head on one voxel grid: a voxel is a bead's where its centre lies in
// the bead's box, and holds the print-order index of the first bead sample that filled it.
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "bead_samples.h"
#include "bead_support.h"
#include "kinematics.h"
#include "machine.h"
#include "mesh.h"
#include "process_defaults.h"
#include "voxel_grid.h"

namespace isolayer::verify {

class SolidColumns;

// What a plan must meet to pass.
struct VerifyThresholds {
  double min_volume_ratio = 0.95;   // deposited / part volume
  double max_volume_ratio = 1.05;
  double min_coverage = 0.97;       // share of interior voxels within reach of a bead
  double max_outside = 0.005;       // share of bead samples outside the part
  double max_unsupported_ratio = 0.1;  // of the planar baseline's unsupported area
  double unsupported_floor = 5;     // mm², allowed whatever the baseline
  std::size_t max_collisions = 0;   // head moves hitting material or the plate
};

struct VerifyOptions {
  SamplingOptions sampling;
  double voxel = 0.25;              // mm
  std::size_t max_voxels = 200'000'000;
  double reach = 0.25;              // mm: an interior point this close to a bead (max-norm, in whole voxels) is covered
  double outside_tolerance = 0.25;  // mm: a bead centre farther than this outside the part is outside; at least 0.87 voxel
  double ht_threshold = process_defaults::ht_threshold;  // Eq. 1
  double support_tolerance = 0.05;  // mm the support cone reaches deeper than the bead is thick (SupportCone)
  double planar_layer = process_defaults::tau0_mm;  // τ0 of the planar baseline, mm; 0: none
  double planar_cell = 0.1;         // the planar baseline's column cells, mm
  machine::Printhead head;           // the machine's
  machine::HeadCheckOptions check;   // collision tolerance and resolution
  machine::BuildPlate plate;
  double sweep_tolerance = 0.25;     // mm: see the header comment
  VerifyThresholds thresholds;
};

// What the machine runs: its table and the joints its file gives each G*-code pose.
struct MachineRun {
  machine::MachineOptions table;
  std::map<std::size_t, machine::JointPose> joints;  // by G*-code line (the machine file's N words)
  std::string file;                                   // the machine file, named in errors
};

// Where the plan goes wrong, per `;LAYER:` block (aligned with PlanSamples::blocks).
struct BlockFigures {
  std::size_t samples = 0, outside = 0, collisions = 0;
  double unsupported_area = 0;  // mm²
  Eigen::Vector3d unsupported_at = Eigen::Vector3d::Zero(), outside_at = Eigen::Vector3d::Zero(),
                  collision_at = Eigen::Vector3d::Zero();  // the first such place in print order
};

struct UncoveredRegion {
  double volume = 0;  // mm³
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
};

struct Points {
  std::vector<Eigen::Vector3d> at;
  std::vector<std::int32_t> block;
};

struct VerifyResult {
  double voxel = 0;
  double part_volume = 0, deposited_volume = 0, volume_ratio = 0;
  std::size_t interior_voxels = 0, covered_voxels = 0;
  double coverage = 0;
  std::size_t samples = 0, outside_samples = 0;
  double fraction_outside = 0;
  double unsupported_area = 0;          // mm², bead footprint beyond the support: per edge, the width in from it that no cone holds, times the sample's length
  std::size_t unsupported_edges = 0, edges = 0;
  double planar_unsupported_area = 0;   // mm², planar layers of planar_layer
  std::size_t planar_layers = 0;
  std::size_t head_moves = 0, head_poses = 0;           // moves checked, poses checked along them
  std::size_t material_collisions = 0, plate_collisions = 0;  // moves whose head hits material, the plate
  // Of the colliding moves: print moves (else travel legs), and those whose material hit was
  // printed in the move's own ;LAYER: block (the pass being printed, not an earlier one).
  std::size_t print_collisions = 0, same_block_collisions = 0;
  // Per colliding move (the rows of `collisions`): its G*-code line, whether it prints, and the
  // block of the bead sample that printed the material hit (-1: the plate).
  std::vector<std::size_t> collision_lines;
  std::vector<unsigned char> collision_print;
  std::vector<std::int32_t> collision_hit_block;
  std::vector<Block> blocks;
  std::vector<BlockFigures> block_figures;
  Points unsupported, outside, collisions;
  std::vector<UncoveredRegion> uncovered;  // largest first, at most 10
  double unsupported_limit = 0;            // mm², what the thresholds allowed
  std::vector<std::string> failures;       // one line each, naming the worst place
  bool passed() const { return failures.empty(); }
};

// @param moves the plan, as parse_gstar reads print.gcode
// @param part  the part as the plan's frame holds it (field.h5's mesh): closed, outward-oriented, mm
// @param machine the machine file's joints (nullptr: none, the head swept about its axis)
// @throw InputError when the grid would be too large (see VerifyOptions::max_voxels), or a
//        G*-code pose has no line in the machine file
VerifyResult verify_plan(const std::vector<post::Move>& moves, const TriangleMesh& part, const VerifyOptions& options,
                         const MachineRun* machine = nullptr);

// The volume a closed outward-oriented surface encloses (divergence theorem), mm³.
double enclosed_volume(const TriangleMesh& surface);

// The region below a bead's top edge inside which material printed earlier supports it
// (bead_support.h): within HT·τ of the edge and acos(1 / HT) of the axis (Eq. 1), the radius
// `tolerance` more (the G*-code's rounding of E, and flat boxes standing for a curved layer).
struct SupportCone {
  double ht = process_defaults::ht_threshold;  // Eq. 1's threshold, a ratio
  double tolerance = 0.05;  // mm
  CappedCone below(const Eigen::Vector3d& edge, const Eigen::Vector3d& down, double thickness) const;
};

// The unsupported area (mm²) of planar layers of thickness `layer` with a vertical nozzle, by
// the same test as a plan's beads: each footprint point of a layer, at the column cells'
// centres on the layer's top, its support region against the boxes of the layer below (one box
// per column cell of that layer's cross-section at its mid-height, as a planar slicer prints
// it). Also returns the number of layers.
// @param part  closed, outward-oriented, mm (the base plane z = 0)
// @param cell  the column cells' edge, mm
double planar_unsupported_area(const TriangleMesh& part, double cell, double layer, const SupportCone& support,
                               std::size_t& layers);

}  // namespace isolayer::verify
