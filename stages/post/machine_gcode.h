#pragma once
// Machine G-code for a tilting-rotary table (kinematics.h) from the G*-code's moves: inverse
// kinematics per pose, moves subdivided where the interpolated joint motion would carry the
// tip off the straight segment, feeds either as tip-speed-compensated F (G94) or inverse time
// (G93). The line that ends a G*-code move carries the G*-code's line number as its N word
// (the lines a subdivision adds carry none), so the two files can be read side by side. And
// the check that goes the other way: a forward-kinematics replay of a machine file against
// the G*-code.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gstar_code.h"
#include "kinematics.h"

namespace isolayer::post {

// The table's kinematics live with the machine (common/machine/kinematics.h), shared with the
// path stage and the verifier.
using machine::Branch;
using machine::forward_kinematics;
using machine::InverseResult;
using machine::inverse_kinematics;
using machine::JointPose;
using machine::MachineOptions;
using machine::machine_tip;
using machine::TableKind;
using machine::ToolPose;

struct MachineCodeOptions {
  MachineOptions machine;
  double tolerance = 0.01;            // mm: largest tip deviation from the straight segment
  int max_subdivision_depth = 12;     // halvings of one move at most
  bool inverse_time = false;          // G93 (F = 1 / minutes of the move) instead of G94
  double travel_feed = 6000;          // tip speed of travels, mm/min (printed as G1: coordinated)
  double rotary_feed_deg_min = 3600;  // for moves that only turn the table
  std::string source = "print.gcode";  // named in errors
};

struct MachineCode {
  std::string text;
  std::size_t lines = 0;
  std::size_t motion_lines = 0;
  std::size_t added_by_subdivision = 0;
  std::size_t singular_poses = 0;    // poses where the rotary axis was held
  double max_deviation_mm = 0;       // tip off the segment, sampled, after subdivision
  double time_min = 0;               // from the feeds
};

// Throws InputError naming the layer, the move and the axis when a pose is out of the limits.
// @param branches per pose (the travel and print moves, in order) the rotary solution to take
//        (machine::inverse_kinematics: the travels' planner picks one per stroke for the head's
//        clearance, MovePlan::branches); empty: every pose the nearest
// @param turns per pose the whole turns the rotary axis makes on the way to it (machine::turned:
//        the travels unwind the table from its rotary limit, MovePlan::turns); empty: none
MachineCode write_machine_gcode(const std::vector<Move>& moves, const MachineCodeOptions& options,
                                const GStarSetup& setup, const std::vector<Branch>& branches = {},
                                const std::vector<int>& turns = {});

struct ReplayReport {
  std::size_t matched = 0;            // G*-code poses found in the machine file
  double max_position_error = 0;      // mm, at the matched poses
  double max_axis_error = 0;          // rad, at matched poses outside the singular zone
  double max_axis_error_singular = 0; // rad, inside it (bounded by the singular angle)
  double max_deviation = 0;           // mm: the tip off its G*-code segment, at and between the lines
};

// The joint values the machine file gives each G*-code pose, by the N word of its line (the
// G*-code line number): what the machine runs, for the verifier's head check.
// @throw std::runtime_error for a bad N word or number
std::map<std::size_t, JointPose> machine_joints(std::string_view machine_text, const MachineOptions& machine);

// Replays `machine_text` through forward kinematics against the G*-code's poses (matched by
// the N words). Throws std::runtime_error when a G*-code pose has no machine line or an N
// word names no G*-code pose.
ReplayReport replay_machine_gcode(std::string_view machine_text, const std::vector<Move>& gstar,
                                  const MachineOptions& machine);

}  // namespace isolayer::post
