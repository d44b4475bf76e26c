#pragma once
// The beads a G*-code plan deposits, as the printer would run it: every print move cut into
// short samples, each a box of the bead's width s_d across the path, its thickness τ along the
// nozzle axis below the tip, τ recovered from the move's filament by Eq. 12
// (ΔE = s_d · τ · Δs / (π r_m²)), and every move of the head (print moves and travel legs)
// with the material printed before it, for the head checks.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "post/gstar_code.h"
#include "printhead.h"
#include "process_defaults.h"

namespace isolayer::verify {

struct SamplingOptions {
  double bead_width = process_defaults::step_over_mm;  // s_d, mm
  double filament_diameter = process_defaults::filament_diameter_mm;  // 2 r_m, mm
  double spacing = 0.5;            // longest sample along a print move, mm
  // Along a print move, the head is checked against every bead sample printed before it but
  // the bead it is laying: the samples within this path length behind the move's start (and
  // the move's own). Travels are checked against everything printed before them.
  double laying_mm = process_defaults::step_over_mm;  // s_d
};

// One `;LAYER:` block of the G*-code: a layer patch or a sub-layer pass (Fig. 18).
struct Block {
  post::LayerMark mark;
  std::size_t line = 0;            // of its ;LAYER: line
  std::int32_t first_sample = 0;   // its first bead sample: earlier material has a smaller index
  double volume = 0;               // filament volume deposited in it, mm³
};

struct BeadSample {
  Eigen::Vector3d tip;     // nozzle tip at the sample's middle (the top of the bead), mm
  Eigen::Vector3d axis;    // unit nozzle axis
  Eigen::Vector3d along;   // unit, the path direction made orthogonal to the axis
  Eigen::Vector3d across;  // unit, axis × along
  double thickness = 0;    // τ, mm
  double width = 0;        // across the path, mm: s_d, or its block's ;WIDTH:
  double length = 0;       // along the path, mm
  std::int32_t block = 0;
  Eigen::Vector3d centre() const { return tip - 0.5 * thickness * axis; }
};

// One move of the head between two poses (a print move, or a travel leg: lift, across, descent).
struct HeadMove {
  machine::HeadPose from, to;
  std::int32_t block = -1;   // the block it moves in (-1: before the first)
  std::int32_t before = 0;   // the bead samples printed before it that it must clear: [0, before)
  bool print = false;        // a print move (else a travel leg or a move that deposits nothing)
  std::size_t line = 0;      // its G*-code line
  std::size_t from_line = 0; // the G*-code line of the move that reached its start pose
};

struct PlanSamples {
  std::vector<Block> blocks;
  std::vector<BeadSample> beads;  // in print order; a bead's index is its print order
  std::vector<HeadMove> moves;    // every move of the head, in order
  double deposited_volume = 0;    // filament volume of all print moves, mm³
  double print_length = 0;        // mm
  Eigen::Vector3d lo, hi;         // bounding box of the beads, mm
};

// Eq. 12 backwards: the bead thickness τ = V / (s_d · Δs) that a filament volume V (mm³)
// makes over a path length Δs (mm) at width s_d (mm).
double volume_thickness(double volume, double width, double length);

// @param moves the plan as parse_gstar reads it
// @throw InputError when a print move deposits before any `;LAYER:` line
PlanSamples sample_plan(const std::vector<post::Move>& moves, const SamplingOptions& options);

}  // namespace isolayer::verify
