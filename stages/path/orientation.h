#pragma once
// Nozzle orientation along a stroke (Section 3, Fig. 14-16): the axis at q points from its
// supporting point q' to q; the moving average of Fig. 15 then replaces each axis by the
// normalised centroid of itself and its neighbours (two before, two after) on the unit sphere.
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace isolayer::path {

// Fig. 15: per point the normalised mean of the axes within `half_window` points either
// side (fewer at the stroke's ends). A constant axis is left unchanged; every result is a
// unit vector (a centroid at the sphere's centre, from opposite axes, keeps the input axis).
std::vector<Eigen::Vector3d> smoothed_axes(const std::vector<Eigen::Vector3d>& axes, int half_window = 2);

// The largest angle between consecutive axes, radians (0 for fewer than two).
double max_turn_angle(const std::vector<Eigen::Vector3d>& axes);

// The angle between two unit vectors, radians (atan2 of the cross and dot products: exact
// near 0 and π, where acos of the dot product is not).
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// What a nozzle axis may be: at most `max_tilt` from +Z (what the machine reaches: a
// tilting-rotary table's tilt is the axis's angle from vertical) and at most `max_off_support`
// from the direction q' -> q of its supporting point (the HT cone: a bead deposited at an angle
// φ from q' -> q overhangs the layer below as HT = 1 / cos φ would, Eq. 1, so φ <= acos(1 / HT)).
struct AxisCone {
  double max_tilt = 2.0943951023931953;         // rad, 120°
  double max_off_support = 0.8410686705679303;  // rad, acos(1 / 1.5) = 48.19°
};

// An axis tilted beyond cone.max_tilt steered back onto the tilt cone: turned towards +Z in
// the plane of the axis and +Z (the nearest axis the machine reaches), or, where that leaves
// the HT cone about `support_direction`, the support direction itself turned onto the tilt
// cone. nullopt where no axis is in both cones (the support direction tilts more than
// max_tilt + max_off_support).
// @param axis unit nozzle axis (after smoothing, Fig. 15)
// @param support_direction unit direction q' -> q at the point (Fig. 14)
// @note an axis within max_tilt is returned unchanged.
std::optional<Eigen::Vector3d> steered_axis(const Eigen::Vector3d& axis, const Eigen::Vector3d& support_direction,
                                            const AxisCone& cone);

}  // namespace isolayer::path
