#include "voxel_grid.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

#include "error.h"

namespace isolayer::verify {

Cell GridFrame::cell(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d u = (p - origin) / voxel;
  return {static_cast<int>(std::floor(u.x() + 0.5)), static_cast<int>(std::floor(u.y() + 0.5)),
          static_cast<int>(std::floor(u.z() + 0.5))};
}

GridFrame frame_around(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double voxel, int margin,
                       std::size_t max_voxels) {
  GridFrame f;
  f.voxel = voxel;
  // Voxel centres on the fixed lattice (k + 1/2)·voxel whatever the box, so that two plans of
  // one part see its interior (and the planar baseline) through the same voxels.
  double count = 1;
  for (int a = 0; a < 3; ++a) {
    f.origin[a] = (std::floor(lo[a] / voxel) - margin + 0.5) * voxel;
    const double n = std::ceil((hi[a] - f.origin[a]) / voxel + 0.5) + margin;
    f.dims[a] = static_cast<int>(std::max(1.0, n));
    count *= f.dims[a];
  }
  if (count > double(max_voxels))
    throw InputError("verify: a grid of " + std::to_string(voxel) + " mm voxels over the plan (" +
                     std::to_string(f.dims[0]) + " x " + std::to_string(f.dims[1]) + " x " + std::to_string(f.dims[2]) +
                     ") exceeds verify.max_voxels = " + std::to_string(max_voxels) +
                     ": set verify.voxel_mm larger (and verify.outside_tolerance_mm to at least 0.87 of it)");
  return f;
}

void Cone::set_half_angle_tangent(double t) {
  tan_half = t;
  cos_half = 1 / std::sqrt(1 + t * t);
}

bool Cone::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - apex;
  const double t = d.dot(axis);
  if (t < 0 || t > length) return false;
  const double r = r0 + t * tan_half;
  return (d - t * axis).squaredNorm() <= r * r;
}

bool Cone::may_touch(const Eigen::Vector3d& c, double radius) const {
  const Eigen::Vector3d d = c - apex;
  const double t = d.dot(axis);
  if (t < -radius || t > length + radius) return false;
  const double tc = std::clamp(t, 0.0, length);
  const double r = r0 + tc * tan_half;
  const double radial2 = (d - t * axis).squaredNorm();
  if (radial2 <= r * r) return true;
  // The distance from a point beside the lateral surface to it is (radial - r)·cos(half-angle);
  // with the height clamped and the ends ignored this is never more than the true distance.
  return (std::sqrt(radial2) - r) * cos_half <= radius;
}

double Cone::lowest_z() const {
  const double side = std::sqrt(std::max(0.0, 1 - axis.z() * axis.z()));
  const double at_apex = apex.z() - r0 * side;
  const double at_end = apex.z() + length * axis.z() - (r0 + length * tan_half) * side;
  return std::min(at_apex, at_end);
}

MinPyramid::MinPyramid(const GridFrame& frame, std::vector<std::int32_t> values) : frame_(frame) {
  dims_.push_back(frame.dims);
  levels_.push_back(std::move(values));
  while (dims_.back()[0] > 1 || dims_.back()[1] > 1 || dims_.back()[2] > 1) {
    const Cell& d = dims_.back();
    const Cell n{(d[0] + 1) / 2, (d[1] + 1) / 2, (d[2] + 1) / 2};
    std::vector<std::int32_t> up(std::size_t(n[0]) * n[1] * n[2], kEmpty);
    const auto& below = levels_.back();
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const std::int32_t v = below[(std::size_t(k) * d[1] + j) * d[0] + i];
          auto& u = up[(std::size_t(k / 2) * n[1] + j / 2) * n[0] + i / 2];
          u = std::min(u, v);
        }
    dims_.push_back(n);
    levels_.push_back(std::move(up));
  }
}

bool MinPyramid::any_below(const Cone& cone, std::int32_t limit) const {
  Eigen::Vector3d hit;
  return any_below(cone, limit, hit);
}

bool MinPyramid::any_below(const Cone& cone, std::int32_t limit, Eigen::Vector3d& hit) const {
  return search(cone, limit, hit);
}
bool MinPyramid::any_below(const machine::HeadChecker::Posed& head, std::int32_t limit, Eigen::Vector3d& hit) const {
  return search(head, limit, hit);
}

template <class Shape>
bool MinPyramid::search(const Shape& cone, std::int32_t limit, Eigen::Vector3d& hit) const {
  struct Item {
    int level, i, j, k;
  };
  Item stack[512];
  int top = 0;
  stack[top++] = {static_cast<int>(levels_.size()) - 1, 0, 0, 0};
  while (top > 0) {
    const Item it = stack[--top];
    const Cell& d = dims_[std::size_t(it.level)];
    if (levels_[std::size_t(it.level)][(std::size_t(it.k) * d[1] + it.j) * d[0] + it.i] >= limit) continue;
    if (it.level == 0) {
      const Eigen::Vector3d c = frame_.centre(it.i, it.j, it.k);
      if (cone.contains(c)) {
        hit = c;
        return true;
      }
      continue;
    }
    // The cell covers base voxels [i·2^l, (i+1)·2^l - 1] (clipped to the grid).
    const int s = 1 << it.level;
    Eigen::Vector3d lo, hi;
    const Cell idx{it.i, it.j, it.k};
    for (int a = 0; a < 3; ++a) {
      lo[a] = idx[a] * s;
      hi[a] = std::min(idx[a] * s + s, frame_.dims[a]) - 1;
    }
    const Eigen::Vector3d centre = frame_.origin + frame_.voxel * 0.5 * (lo + hi);
    const double radius = frame_.voxel * (0.5 * (hi - lo) + 0.5 * Eigen::Vector3d::Ones()).norm();
    if (!cone.may_touch(centre, radius)) continue;
    const Cell& cd = dims_[std::size_t(it.level - 1)];
    // Children pushed in reverse so that they are visited in index order (a fixed order).
    for (int c = 7; c >= 0; --c) {
      const int ci = 2 * it.i + (c & 1), cj = 2 * it.j + ((c >> 1) & 1), ck = 2 * it.k + ((c >> 2) & 1);
      if (ci >= cd[0] || cj >= cd[1] || ck >= cd[2]) continue;
      stack[top++] = {it.level - 1, ci, cj, ck};
    }
  }
  return false;
}

}  // namespace isolayer::verify
