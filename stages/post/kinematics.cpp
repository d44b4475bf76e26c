#include "kinematics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "gstar_code.h"

namespace isolayer::post {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

Eigen::Vector3d tilt_axis(const MachineOptions& m) {
  return m.kind == TableKind::BC ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
}

// The rotation of the part for physical angles t (tilt) and c (rotary): Rz(c) first, then the tilt.
Eigen::Matrix3d table_rotation(double t, double c, const MachineOptions& m) {
  return (Eigen::AngleAxisd(t, tilt_axis(m)) * Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ())).toRotationMatrix();
}

double degrees(double rad) { return rad * 180 / std::numbers::pi; }

std::string out_of_range(char letter, double value, double lo, double hi, bool angle) {
  const auto show = [&](double v) { return fixed(angle ? degrees(v) : v, 3); };
  return std::string(1, letter) + " = " + show(value) + (angle ? "°" : " mm") + " is outside its limits [" + show(lo) +
         ", " + show(hi) + "]";
}

// The rotary value of the turn nearest `near` that lies within the limits, if any.
std::optional<double> unwrap_rotary(double value, double near, const MachineOptions& m) {
  const double k0 = std::round((near - value) / kTwoPi);
  std::optional<double> best;
  for (double k : {k0, k0 - 1, k0 + 1}) {
    const double v = value + k * kTwoPi;
    if (v < m.rotary_min || v > m.rotary_max) continue;
    if (!best || std::abs(v - near) < std::abs(*best - near)) best = v;
  }
  return best;
}

}  // namespace

ToolPose forward_kinematics(const JointPose& j, const MachineOptions& m) {
  const double t = m.tilt_direction * j.tilt, c = m.rotary_direction * j.rotary;
  const Eigen::Matrix3d R = table_rotation(t, c, m);
  // Machine tip m = T (Rz (p - rc) + rc - tc) + tc, so p = R^T (m - tc) + Rz^T (tc - rc) + rc.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ToolPose pose;
  pose.tip = R.transpose() * (j.linear - m.tilt_center) + Rz.transpose() * (m.tilt_center - m.rotary_center) + m.rotary_center;
  pose.axis = R.transpose() * Eigen::Vector3d::UnitZ();
  return pose;
}

Eigen::Vector3d machine_tip(const Eigen::Vector3d& tip, double tilt, double rotary, const MachineOptions& m) {
  const double t = m.tilt_direction * tilt, c = m.rotary_direction * rotary;
  // m = T (Rz (p - rc) + rc - tc) + tc.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return table_rotation(t, c, m) * tip + Eigen::AngleAxisd(t, tilt_axis(m)) * (m.rotary_center - Rz * m.rotary_center - m.tilt_center) +
         m.tilt_center;
}

InverseResult inverse_kinematics(const ToolPose& pose, const std::optional<JointPose>& previous, const MachineOptions& m) {
  const Eigen::Vector3d a = pose.axis.normalized();
  const Eigen::Vector3d u = tilt_axis(m), w = u.cross(Eigen::Vector3d::UnitZ());
  const double theta = std::acos(std::clamp(a.z(), -1.0, 1.0));
  const JointPose prev = previous.value_or(JointPose{});
  InverseResult result;
  // Physical rotary angles to try: the two exact solutions, or the held angle near vertical.
  std::vector<double> rotary;
  if (theta < m.singular_angle) {
    result.singular = true;
    rotary.push_back(m.rotary_direction * prev.rotary);
  } else {
    // Rz(c) must turn the axis's horizontal part onto -w (tilt +θ) or +w (tilt -θ), since the
    // tilt by t takes cos t Z - sin t w onto Z.
    const double phi = std::atan2(a.y(), a.x()), psi = std::atan2(w.y(), w.x());
    rotary = {psi + std::numbers::pi - phi, psi - phi};
  }
  double best_cost = std::numeric_limits<double>::infinity();
  for (double c : rotary) {
    const Eigen::Vector3d v = Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()) * a;
    const double t = std::atan2(-v.dot(w), v.z());  // the tilt that brings v nearest +Z
    const double tilt = m.tilt_direction * t;
    const auto r = unwrap_rotary(m.rotary_direction * c, prev.rotary, m);
    if (tilt < m.tilt_min || tilt > m.tilt_max) {
      result.problem = out_of_range(m.letters[3], tilt, m.tilt_min, m.tilt_max, true);
      continue;
    }
    if (!r) {
      result.problem = out_of_range(m.letters[4], m.rotary_direction * c, m.rotary_min, m.rotary_max, true);
      continue;
    }
    const double cost = std::abs(tilt - prev.tilt) + std::abs(*r - prev.rotary);
    if (cost >= best_cost) continue;
    JointPose j;
    j.tilt = tilt;
    j.rotary = *r;
    j.linear = machine_tip(pose.tip, j.tilt, j.rotary, m);
    bool inside = true;
    for (int k = 0; k < 3; ++k)
      if (j.linear[k] < m.linear_min[k] || j.linear[k] > m.linear_max[k]) {
        result.problem = out_of_range(m.letters[static_cast<std::size_t>(k)], j.linear[k], m.linear_min[k], m.linear_max[k], false);
        inside = false;
      }
    if (!inside) continue;
    best_cost = cost;
    result.joints = j;
  }
  if (result.joints) result.problem.clear();
  return result;
}

}  // namespace isolayer::post
