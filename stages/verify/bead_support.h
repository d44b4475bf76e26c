#pragma once
// The support test of a bead edge against the exact boxes of the beads printed before it: the
// edge is supported where the region that Eq. 1's HT threshold allows below it meets an earlier
// bead's box, or reaches the build plate. The region holds the points within HT·τ of the edge
// (δ_H ≤ HT·τ, Eq. 1) in directions within acos(1 / HT) of the nozzle axis: a cone capped by a
// sphere. On planar layers, where the layer below lies τ down, it allows the overhang
// τ·tan(acos(1 / HT)) of Eq. 1 (0.56 mm per 0.5 mm layer at HT 1.5); on curved layers, whose gap
// widens across a bead, it allows a gap below the edge up to HT·τ, as Eq. 1 does. Boxes, not
// voxel centres, so that the test is the threshold itself and not the threshold blurred by a voxel.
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

// The points within `radius` of `apex` whose direction from it lies within the half-angle of
// `axis`: a cone capped by a sphere.
struct CappedCone {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitZ();  // unit
  double cos_half = 1, sin_half = 0;                 // of the half-angle
  double radius = 0;                                 // mm
  bool contains(const Eigen::Vector3d& p) const;
  double lowest_z() const;
};

// The points of a box and of a capped cone farthest along a direction `d` (support functions).
Eigen::Vector3d farthest_point(const BeadBox& box, const Eigen::Vector3d& d);
Eigen::Vector3d farthest_point(const CappedCone& cone, const Eigen::Vector3d& d);

// Whether a capped cone and a box share a point (touching included), exactly up to rounding.
bool intersects(const CappedCone& cone, const BeadBox& box);

// The boxes of a plan's bead samples, in print order, binned on a uniform grid of `cell` mm so
// that a cone visits only the boxes near it.
class BeadBoxIndex {
 public:
  // @param boxes in print order (a box's index is its print order)
  // @param cell bin edge, mm (about the longest box edge is a good choice)
  // @throw InputError when the bins over the boxes' extent would exceed `max_bins`
  BeadBoxIndex(std::vector<BeadBox> boxes, double cell, std::size_t max_bins);
  // Whether some box printed before `before` (index below it) meets the cone.
  bool any_before(const CappedCone& cone, std::int32_t before) const;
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
