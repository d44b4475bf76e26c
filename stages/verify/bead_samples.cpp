#include "bead_samples.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "error.h"

namespace isolayer::verify {
namespace {

// A unit vector orthogonal to `axis`: the path direction made so, or any where it is parallel.
Eigen::Vector3d orthogonal_direction(const Eigen::Vector3d& direction, const Eigen::Vector3d& axis) {
  Eigen::Vector3d d = direction - direction.dot(axis) * axis;
  if (d.norm() > 1e-9) return d.normalized();
  d = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (d - d.dot(axis) * axis).normalized();
}

Eigen::Vector3d blend(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  const Eigen::Vector3d v = (1 - t) * a + t * b;
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : a;
}

}  // namespace

PlanSamples sample_plan(const std::vector<post::Move>& moves, const SamplingOptions& o) {
  PlanSamples out;
  const double filament_area = std::numbers::pi * 0.25 * o.filament_diameter * o.filament_diameter;
  out.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  out.hi = -out.lo;
  Eigen::Vector3d tip = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
  double e = 0;
  bool have_pose = false;
  const auto block = [&] { return static_cast<std::int32_t>(out.blocks.size()) - 1; };
  const auto printed = [&] { return static_cast<std::int32_t>(out.beads.size()); };
  // Poses of the head along a move from the current pose, at most head_spacing apart, its end included.
  const auto head_poses = [&](const post::Move& m) {
    const double length = (m.tip - tip).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / o.head_spacing)));
    for (int s = 1; s <= n; ++s) {
      const double t = double(s) / n;
      out.poses.push_back({(1 - t) * tip + t * m.tip, blend(axis, m.axis, t), block()});
    }
  };
  for (const post::Move& m : moves) {
    switch (m.kind) {
      case post::Move::Kind::Layer: {
        Block b;
        b.mark = m.layer;
        b.line = m.line;
        b.first_sample = printed();
        out.blocks.push_back(b);
        break;
      }
      case post::Move::Kind::Retract:
        e = m.e;
        break;
      case post::Move::Kind::Travel: {
        if (have_pose) head_poses(m);
        tip = m.tip, axis = m.axis, have_pose = true;
        break;
      }
      case post::Move::Kind::Print: {
        const double de = m.e - e;
        const double length = (m.tip - tip).norm();
        if (de > 0 && block() < 0)
          throw InputError("line " + std::to_string(m.line) + ": a print move deposits before the first ;LAYER: line");
        if (de > 0) {
          const double volume = de * filament_area;
          out.deposited_volume += volume;
          out.blocks.back().volume += volume;
          out.print_length += length;
        }
        if (have_pose && de > 0 && length > 0) {
          // Eq. 12 backwards: the thickness that this filament over this length at width s_d makes.
          const double thickness = volume_thickness(de * filament_area, o.bead_width, length);
          const int n = std::max(1, static_cast<int>(std::ceil(length / o.spacing)));
          const Eigen::Vector3d direction = (m.tip - tip) / length;
          for (int s = 0; s < n; ++s) {
            const double t = (s + 0.5) / n;
            BeadSample b;
            b.tip = (1 - t) * tip + t * m.tip;
            b.axis = blend(axis, m.axis, t);
            b.along = orthogonal_direction(direction, b.axis);
            b.across = b.axis.cross(b.along);
            b.thickness = thickness;
            b.length = length / n;
            b.block = block();
            out.beads.push_back(b);
            for (const Eigen::Vector3d& p : {b.tip, Eigen::Vector3d(b.tip - thickness * b.axis)}) {
              out.lo = out.lo.cwiseMin(p - 0.5 * o.bead_width * Eigen::Vector3d::Ones());
              out.hi = out.hi.cwiseMax(p + 0.5 * o.bead_width * Eigen::Vector3d::Ones());
            }
          }
          head_poses(m);
        } else if (have_pose && length > 0) {
          head_poses(m);  // a G1 move that deposits nothing moves the head like a travel
        }
        tip = m.tip, axis = m.axis, e = m.e, have_pose = true;
        break;
      }
    }
  }
  return out;
}

double volume_thickness(double volume, double width, double length) { return volume / (width * length); }

}  // namespace isolayer::verify
