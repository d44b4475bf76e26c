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

double max_turn_angle(const std::vector<Eigen::Vector3d>& axes) {
  double m = 0;
  for (std::size_t i = 1; i < axes.size(); ++i)
    m = std::max(m, std::atan2(axes[i - 1].cross(axes[i]).norm(), axes[i - 1].dot(axes[i])));
  return m;
}

}  // namespace isolayer::path
