#include "bead_support.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "convex_intersection.h"
#include "error.h"

namespace isolayer::verify {

namespace {

Eigen::Vector3d extent_of(const BeadBox& b) {
  Eigen::Vector3d e;
  for (int a = 0; a < 3; ++a)
    e[a] = b.half[0] * std::abs(b.along[a]) + b.half[1] * std::abs(b.across[a]) + b.half[2] * std::abs(b.axis[a]);
  return e;
}

}  // namespace

Eigen::Vector3d farthest_point(const BeadBox& b, const Eigen::Vector3d& d) {
  const double sa = d.dot(b.along) >= 0 ? 1 : -1, sc = d.dot(b.across) >= 0 ? 1 : -1, sx = d.dot(b.axis) >= 0 ? 1 : -1;
  return b.centre + sa * b.half[0] * b.along + sc * b.half[1] * b.across + sx * b.half[2] * b.axis;
}

bool CappedCone::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - apex;
  const double n = d.norm();
  return n <= radius && d.dot(axis) >= cos_half * n;
}

double CappedCone::lowest_z() const { return farthest_point(*this, -Eigen::Vector3d::UnitZ()).z(); }

Eigen::Vector3d farthest_point(const CappedCone& c, const Eigen::Vector3d& d) {
  const double n = d.norm();
  if (n == 0) return c.apex;
  const double along = d.dot(c.axis);
  // A direction inside the cone: the cap's point along it.
  if (along >= c.cos_half * n) return c.apex + c.radius / n * d;
  // Otherwise the rim circle where the cap meets the cone's side, or the apex. Along the axis
  // (backwards) every rim point is as far: any will do (the rounding left in the radial part of
  // such a direction is no direction at all).
  const Eigen::Vector3d radial = d - along * c.axis;
  const double r = radial.norm();
  const Eigen::Vector3d out = r > 1e-9 * n ? Eigen::Vector3d(radial / r) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d rim = c.apex + c.radius * (c.cos_half * c.axis + c.sin_half * out);
  return (rim - c.apex).dot(d) > 0 ? rim : c.apex;
}

bool intersects(const CappedCone& cone, const BeadBox& box) {
  const Eigen::Vector3d middle = cone.apex + 0.5 * cone.radius * cone.axis;
  return convex_solids_intersect([&](const Eigen::Vector3d& d) { return farthest_point(cone, d); },
                                 [&](const Eigen::Vector3d& d) { return farthest_point(box, d); }, middle - box.centre);
}

BeadBoxIndex::BeadBoxIndex(std::vector<BeadBox> boxes, double cell, std::size_t max_bins)
    : boxes_(std::move(boxes)), cell_(cell) {
  if (boxes_.empty()) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const BeadBox& b : boxes_) {
    const Eigen::Vector3d e = extent_of(b);
    lo = lo.cwiseMin(b.centre - e), hi = hi.cwiseMax(b.centre + e);
  }
  origin_ = lo;
  double count = 1;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::floor((hi[a] - lo[a]) / cell_)) + 1);
    count *= dims_[a];
  }
  if (count > double(max_bins))
    throw InputError("verify: " + std::to_string(std::size_t(count)) + " bins of " + std::to_string(cell_) +
                     " mm over the plan's beads exceed the limit of " + std::to_string(max_bins) +
                     " (verify.max_voxels): set verify.voxel_mm larger");
  auto bin_range = [&](const BeadBox& b, Cell& from, Cell& to) {
    const Eigen::Vector3d e = extent_of(b);
    for (int a = 0; a < 3; ++a) {
      from[a] = std::clamp(static_cast<int>(std::floor((b.centre[a] - e[a] - origin_[a]) / cell_)), 0, dims_[a] - 1);
      to[a] = std::clamp(static_cast<int>(std::floor((b.centre[a] + e[a] - origin_[a]) / cell_)), 0, dims_[a] - 1);
    }
  };
  const std::size_t bins = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  auto bin_of = [&](int i, int j, int k) { return (std::size_t(k) * dims_[1] + j) * dims_[0] + i; };
  // Two passes (count, then fill) in print order, so that each bin's boxes come out ascending.
  offsets_.assign(bins + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> next;
    if (pass == 1) {
      for (std::size_t b = 0; b < bins; ++b) offsets_[b + 1] += offsets_[b];
      entries_.resize(offsets_[bins]);
      next.assign(offsets_.begin(), offsets_.end() - 1);
    }
    for (std::size_t s = 0; s < boxes_.size(); ++s) {
      Cell from, to;
      bin_range(boxes_[s], from, to);
      for (int k = from[2]; k <= to[2]; ++k)
        for (int j = from[1]; j <= to[1]; ++j)
          for (int i = from[0]; i <= to[0]; ++i) {
            if (pass == 0)
              ++offsets_[bin_of(i, j, k) + 1];
            else
              entries_[next[bin_of(i, j, k)]++] = static_cast<std::int32_t>(s);
          }
    }
  }
}

bool BeadBoxIndex::any_before(const CappedCone& cone, std::int32_t before) const {
  if (boxes_.empty() || before <= 0) return false;
  const Eigen::Vector3d lo = cone.apex.array() - cone.radius, hi = cone.apex.array() + cone.radius;
  Cell from, to;
  for (int a = 0; a < 3; ++a) {
    from[a] = static_cast<int>(std::floor((lo[a] - origin_[a]) / cell_));
    to[a] = static_cast<int>(std::floor((hi[a] - origin_[a]) / cell_));
    if (to[a] < 0 || from[a] >= dims_[a]) return false;
    from[a] = std::max(from[a], 0), to[a] = std::min(to[a], dims_[a] - 1);
  }
  for (int k = from[2]; k <= to[2]; ++k)
    for (int j = from[1]; j <= to[1]; ++j)
      for (int i = from[0]; i <= to[0]; ++i) {
        const std::size_t bin = (std::size_t(k) * dims_[1] + j) * dims_[0] + i;
        for (std::uint32_t e = offsets_[bin]; e < offsets_[bin + 1]; ++e) {
          const std::int32_t s = entries_[e];
          if (s >= before) break;  // ascending: the rest were printed later
          const BeadBox& b = boxes_[std::size_t(s)];
          const double reach = cone.radius + b.bounding_radius();
          if ((b.centre - cone.apex).squaredNorm() <= reach * reach && intersects(cone, b)) return true;
        }
      }
  return false;
}

}  // namespace isolayer::verify
