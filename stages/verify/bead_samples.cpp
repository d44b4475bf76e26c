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
  std::size_t pose_line = 0;  // the line of the move that reached (tip, axis)
  const auto block = [&] { return static_cast<std::int32_t>(out.blocks.size()) - 1; };
  const auto printed = [&] { return static_cast<std::int32_t>(out.beads.size()); };
  // Path length printed up to the end of each bead sample, for the bead being laid.
  std::vector<double> printed_to;
  const auto head_move = [&](const post::Move& m, bool print) {
    HeadMove h{{tip, axis}, {m.tip, m.axis}, block(), printed(), print, m.line, pose_line};
    if (print && block() >= 0) {
      // The samples ending within laying_mm behind the move's start are the bead being laid.
      const double start = printed_to.empty() ? 0 : printed_to.back();
      const auto first = std::upper_bound(printed_to.begin(), printed_to.end(), start - o.laying_mm);
      h.before = std::max(out.blocks.back().first_sample, static_cast<std::int32_t>(first - printed_to.begin()));
    }
    out.moves.push_back(h);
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
        if (have_pose) head_move(m, false);
        tip = m.tip, axis = m.axis, have_pose = true, pose_line = m.line;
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
          head_move(m, true);  // before its own samples: they are the bead it lays
          // Eq. 12 backwards: the thickness that this filament over this length at width s_d (or
          // the block's ;WIDTH:, thin walls) makes.
          const double width = out.blocks.back().mark.width > 0 ? out.blocks.back().mark.width : o.bead_width;
          const double thickness = volume_thickness(de * filament_area, width, length);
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
            b.width = width;
            b.length = length / n;
            b.block = block();
            out.beads.push_back(b);
            printed_to.push_back((printed_to.empty() ? 0 : printed_to.back()) + b.length);
            for (const Eigen::Vector3d& p : {b.tip, Eigen::Vector3d(b.tip - thickness * b.axis)}) {
              out.lo = out.lo.cwiseMin(p - 0.5 * width * Eigen::Vector3d::Ones());
              out.hi = out.hi.cwiseMax(p + 0.5 * width * Eigen::Vector3d::Ones());
            }
          }
        } else if (have_pose && (length > 0 || !m.axis.isApprox(axis))) {
          head_move(m, false);  // a G1 move that deposits nothing moves the head like a travel
        }
        tip = m.tip, axis = m.axis, e = m.e, have_pose = true, pose_line = m.line;
        break;
      }
    }
  }
  return out;
}

double volume_thickness(double volume, double width, double length) { return volume / (width * length); }

}  // namespace isolayer::verify
