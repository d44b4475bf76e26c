#pragma once
// The beads a layer patch has printed so far, as obstacles for the printhead's check (issue 15:
// the head must clear the strokes of the current pass already printed, not only earlier
// patches). The printed layers below are their top surfaces (head_clearance.h); the patch's own
// surface cannot stand for its beads, since the nozzle tip lies on it: only the part its
// earlier strokes have covered is material, and of the stroke being planned the part laid
// more than s_d behind the nozzle (the verifier's laying length), which on a small ring round a
// steep layer (the kitten's ears) rises into the tilted nozzle cone two millimetres back.
//
// A bead is taken as the verifier takes it (stages/verify/bead_samples.h): under the tip along
// the axis, `thickness` deep and `width` across the path. Here it is the union of balls of
// radius τ/2 centred τ/2 under the tip, rows of them across the width and along the stroke no
// more than τ/(2√2) apart, so that the union's surface lies within 0.14 τ/2 of the bead's but
// at its four long edges, rounded by τ/2. Its top is the tip's height, so the head's tip on the
// next ring, a step-over away, is clear.
#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "toolpath.h"

namespace isolayer::path {

class PrintedBeads {
 public:
  // Adds the beads of one printed stroke: between consecutive points thickness and axis vary
  // linearly; the last point's thickness and axis stand for its segment's end.
  // @param width the bead's width across the path, mm (> 0)
  void add(const Stroke& stroke, double width);

  // Whether some bead comes within `radius` of `centre` (mm, part frame), of those laid up to
  // path length `up_to` along their stroke (mm from its first point; infinity: all). The
  // stroke being planned is checked against its own earlier part so.
  bool any_within(const Eigen::Vector3d& centre, double radius,
                  double up_to = std::numeric_limits<double>::infinity()) const;

  bool empty() const { return trees_.empty(); }
  std::size_t balls() const;

 private:
  struct Ball {
    Eigen::Vector3d centre;
    double radius;
    double arc;  // path length from the stroke's first point, mm
  };
  struct Node {
    Eigen::AlignedBox3d box;  // of its balls (centre ± radius)
    double first_arc = 0;     // the least arc of its balls
    int left = -1, right = -1;  // children; -1: a leaf of balls [first, first + count)
    int first = 0, count = 0;
  };
  // One bounding-box tree per stroke (balls reordered into its leaves).
  struct Tree {
    std::vector<Ball> balls;
    std::vector<Node> nodes;  // nodes[0] the root
  };
  static int build(Tree& t, int first, int count);
  std::vector<Tree> trees_;
};

}  // namespace isolayer::path
