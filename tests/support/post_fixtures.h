#pragma once
// Toolpaths, meshes and machines for the post stage's tests (test_kinematics, test_gstar_code,
// test_travel, test_travel_search, test_machine_gcode, test_printer_files): small strokes with
// ΔE by Eq. 12, concentric disks, flat rectangles and ridges of printed material.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "gstar_code.h"
#include "kinematics.h"
#include "mesh.h"
#include "path/toolpath.h"

namespace isolayer::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = kPi / 180;

inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The unit axis `tilt` rad from +Z, turned `azimuth` rad about Z from +X.
inline Eigen::Vector3d axis_at(double tilt, double azimuth) {
  return {std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt)};
}

// A tilting-rotary table with its centres off the origin (so that no term of the kinematics
// vanishes) and a tilt range of ±100°.
inline machine::MachineOptions table_machine(machine::TableKind kind) {
  machine::MachineOptions m;
  m.kind = kind;
  m.tilt_center = {3, -7, -60};
  m.rotary_center = {1.5, 2.5, 0};
  m.tilt_min = -100 * kDeg;
  m.tilt_max = 100 * kDeg;
  return m;
}

// A stroke along `points` with the given axes, ΔE by Eq. 12 at thickness τ (s_d = 1, r_m = 0.875).
inline path::Stroke stroke(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& axes,
                           double tau = 0.5) {
  path::Stroke s;
  s.positions = points;
  s.axes = axes;
  for (std::size_t i = 0; i < points.size(); ++i) {
    s.thickness.push_back(tau);
    s.extrusion.push_back(i == 0 ? 0.0 : tau * (points[i] - points[i - 1]).norm() / (kPi * 0.875 * 0.875));
  }
  return s;
}

// Concentric circles of radius 1..rings at height z, one stroke each; the axis leans out by
// `lean` per mm of radius (so that I J K are not all zero).
inline path::Pass disk_pass(int rings, double z, double lean) {
  path::Pass p;
  p.delta = z;
  for (int r = 1; r <= rings; ++r) {
    std::vector<Eigen::Vector3d> pts, axes;
    const int n = 12 * r;
    for (int i = 0; i <= n; ++i) {
      const double t = 2 * kPi * i / n;
      pts.emplace_back(r * std::cos(t), r * std::sin(t), z);
      axes.push_back(axis_at(lean * r, t));
    }
    p.strokes.push_back(stroke(pts, axes));
  }
  return p;
}

// A ridge along y (|y| <= 20): two faces from x = -3 and 3 on the plate up to x = 0 at `height`.
inline TriangleMesh tent(double height) {
  TriangleMesh ridge;
  ridge.V.resize(6, 3);
  ridge.V << -3, -20, 0, 0, -20, height, 3, -20, 0, -3, 20, 0, 0, 20, height, 3, 20, 0;
  ridge.F.resize(4, 3);
  ridge.F << 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4;
  return ridge;
}

// A mesh of two triangles over [x0, x1] x [y0, y1] at height z.
inline TriangleMesh rectangle(double x0, double x1, double y0, double y1, double z) {
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  return m;
}

// The moves that carry a pose: prints and travels.
inline std::vector<post::Move> poses_only(const std::vector<post::Move>& moves) {
  std::vector<post::Move> out;
  for (const auto& m : moves)
    if (m.kind == post::Move::Kind::Print || m.kind == post::Move::Kind::Travel) out.push_back(m);
  return out;
}

}  // namespace isolayer::test
