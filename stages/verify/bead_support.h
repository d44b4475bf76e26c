#pragma once
// The support test of a bead edge against the exact boxes of the beads printed before it: the
// edge is supported where the cone that Eq. 1's HT threshold allows below it (apex at the edge,
// down the nozzle axis, half-angle acos(1 / HT), as deep as the bead is thick and a small
// tolerance more) meets an earlier bead's box, or reaches the build plate. Boxes, not voxel
// centres, so that the test is the threshold itself and not the threshold blurred by a voxel.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "voxel_grid.h"

namespace isolayer::verify {

// A bead sample's solid: a box about `centre`, its edges along the three unit axes.
struct BeadBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d along = Eigen::Vector3d::UnitX(), across = Eigen::Vector3d::UnitY(),
                  axis = Eigen::Vector3d::UnitZ();  // orthonormal
  Eigen::Vector3d half = Eigen::Vector3d::Zero();   // half the edge lengths along (along, across, axis), mm
  double bounding_radius() const { return half.norm(); }
};

// The points of a box and of a cone farthest along a direction `d` (support functions).
Eigen::Vector3d farthest_point(const BeadBox& box, const Eigen::Vector3d& d);
Eigen::Vector3d farthest_point(const Cone& cone, const Eigen::Vector3d& d);

// Whether a cone and a box share a point (touching included), exactly up to rounding.
bool intersects(const Cone& cone, const BeadBox& box);

// The boxes of a plan's bead samples, in print order, binned on a uniform grid of `cell` mm so
// that a cone visits only the boxes near it.
class BeadBoxIndex {
 public:
  // @param boxes in print order (a box's index is its print order)
  // @param cell bin edge, mm (about the longest box edge is a good choice)
  // @throw InputError when the bins over the boxes' extent would exceed `max_bins`
  BeadBoxIndex(std::vector<BeadBox> boxes, double cell, std::size_t max_bins);
  // Whether some box printed before `before` (index below it) meets the cone.
  bool any_before(const Cone& cone, std::int32_t before) const;
  const std::vector<BeadBox>& boxes() const { return boxes_; }

 private:
  std::vector<BeadBox> boxes_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_ = 1;
  Cell dims_{0, 0, 0};
  std::vector<std::uint32_t> offsets_;  // per bin, into entries_ (CSR)
  std::vector<std::int32_t> entries_;   // box indices, ascending within a bin
};

}  // namespace isolayer::verify
