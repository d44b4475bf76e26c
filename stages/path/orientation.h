#pragma once
// Nozzle orientation along a stroke (Section 3, Fig. 14-16): the axis at q points from its
// supporting point q' to q; the moving average of Fig. 15 then replaces each axis by the
// normalised centroid of itself and its neighbours (two before, two after) on the unit sphere.
#include <Eigen/Core>
#include <vector>

namespace isolayer::path {

// Fig. 15: per point the normalised mean of the axes within `half_window` points either
// side (fewer at the stroke's ends). A constant axis is left unchanged; every result is a
// unit vector (a centroid at the sphere's centre, from opposite axes, keeps the input axis).
std::vector<Eigen::Vector3d> smoothed_axes(const std::vector<Eigen::Vector3d>& axes, int half_window = 2);

// The largest angle between consecutive axes, radians (0 for fewer than two).
double max_turn_angle(const std::vector<Eigen::Vector3d>& axes);

}  // namespace isolayer::path
