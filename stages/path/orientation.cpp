#include "orientation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace isolayer::path {

std::vector<Eigen::Vector3d> smoothed_axes(const std::vector<Eigen::Vector3d>& axes, int half_window) {
  const long n = static_cast<long>(axes.size());
  std::vector<Eigen::Vector3d> out(axes.size());
  for (long i = 0; i < n; ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (long j = std::max(0L, i - half_window); j <= std::min(n - 1, i + half_window); ++j) sum += axes[std::size_t(j)];
    const double len = sum.norm();
    out[std::size_t(i)] = len > 1e-12 ? Eigen::Vector3d(sum / len) : axes[std::size_t(i)];
  }
  return out;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

double max_turn_angle(const std::vector<Eigen::Vector3d>& axes) {
  double m = 0;
  for (std::size_t i = 1; i < axes.size(); ++i) m = std::max(m, angle_between(axes[i - 1], axes[i]));
  return m;
}

namespace {
// The unit vector at `tilt` from +Z on the great circle from +Z through `a` (for a = -Z, whose
// circle is any, through `fallback`'s horizontal part, else +X).
Eigen::Vector3d at_tilt(const Eigen::Vector3d& a, double tilt, const Eigen::Vector3d& fallback) {
  Eigen::Vector3d h(a.x(), a.y(), 0);
  if (h.norm() < 1e-12) h = Eigen::Vector3d(fallback.x(), fallback.y(), 0);
  if (h.norm() < 1e-12) h = Eigen::Vector3d::UnitX();
  return std::cos(tilt) * Eigen::Vector3d::UnitZ() + std::sin(tilt) * h.normalized();
}
}  // namespace

std::optional<Eigen::Vector3d> steered_axis(const Eigen::Vector3d& axis, const Eigen::Vector3d& support_direction,
                                            const AxisCone& cone) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (angle_between(axis, z) <= cone.max_tilt) return axis;
  // Steered just inside the limit (10 µrad), so that the G*-code's rounded rotation vector and
  // the machine's inverse kinematics still find it within a table limit equal to max_tilt.
  const double tilt = cone.max_tilt - 1e-5;
  const Eigen::Vector3d nearest = at_tilt(axis, tilt, support_direction);
  if (angle_between(nearest, support_direction) <= cone.max_off_support) return nearest;
  const Eigen::Vector3d s = angle_between(support_direction, z) <= cone.max_tilt
                                ? support_direction
                                : Eigen::Vector3d(at_tilt(support_direction, tilt, axis));
  if (angle_between(s, support_direction) <= cone.max_off_support) return s;
  return std::nullopt;
}

}  // namespace isolayer::path
