#pragma once
// Whether the printhead, at a nozzle pose, stays clear of the material printed before the
// layer patch being planned (the paper's first named limitation, Section 5, Fig. 28(a): local
// interference) and of the build plate.
//
// The head is the nozzle cone about the axis above the tip (tip radius, half-angle, length),
// shrunk by a contact tolerance as the verifier shrinks it (its tip radius less the tolerance).
// The printed material is the union of the printed layers' top surfaces (slice.h5's final layer
// meshes, one exact triangle hierarchy each, common/printed_part): material lies between
// stacked layer surfaces at most τ_u apart, so a solid none of whose points is near a printed
// surface, and that is not wholly inside one layer, holds none.
//
// The cone is covered by pieces (cylindrical sectors in the cone's frame: heights, radii,
// angles) each inside a ball about its centre; a piece is clear when no printed triangle lies
// within its ball (a bounded nearest-triangle query). A piece that is not is split in two along
// its longest extent until either every piece is clear, or a ball inscribed in the cone about a
// piece's centre holds material (a hit), or a piece whose ball is at most `resolution` in radius
// still touches material (a hit). So the answer "clear" is exact (no point of the
// cone is on a printed surface), and "hit" means material within `resolution` of the cone's
// bounding cylinder slices: no collision larger than `resolution` is missed, and a contact
// closer than that may be reported.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "surface_trees.h"

namespace isolayer::path {

struct HeadCone {
  double tip_radius = 0.5;                 // mm, at the tip
  double half_angle = 0.5235987755982988;  // rad, 30°
  double length = 10;                      // mm along the axis
  double tolerance = 0.25;   // mm the tip radius is shrunk by: closer contact is not a collision (as verify)
  double resolution = 0.1;   // mm: the radius of the smallest piece tested; a touch then counts as a hit
};

enum class HeadHit : std::uint8_t { none = 0, material = 1, plate = 2 };

// The printed surfaces one layer patch's head must clear (those printed before it) and the
// plate z = 0.
class HeadClearance {
 public:
  // @param before the hierarchies of the surfaces printed before the patch (not owned: they
  //               must outlive this object), in any order
  // @param head   the cone
  // @throw std::invalid_argument where tip_radius, length or resolution is not positive, the
  //        tolerance is negative or half_angle is outside [0°, 90°)
  HeadClearance(std::vector<const part::TriangleHierarchy*> before, const HeadCone& head);

  // Whether the head at `tip` (mm, part frame, plate at z = 0) with unit `axis` (from the tip
  // up the nozzle) stays clear: the plate first (the cone's lowest point below z = 0), then the
  // printed material.
  // @note one object is not to be shared between threads (check() keeps scratch space and a
  // query count); plan_patch makes one per layer patch.
  HeadHit check(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis) const;

  // Bounded triangle queries check() has made so far (the cost figure of the report).
  std::size_t queries() const { return queries_; }

 private:
  bool touches(const Eigen::Vector3d& centre, double radius) const;
  std::vector<const part::TriangleHierarchy*> before_;
  HeadCone head_;
  double tip_radius_ = 0, tan_half_ = 0, cos_half_ = 1;
  mutable std::size_t queries_ = 0;
  mutable std::vector<const part::TriangleHierarchy*> near_;  // scratch: surfaces within reach of one pose
};

}  // namespace isolayer::path
