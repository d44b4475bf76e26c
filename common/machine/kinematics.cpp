#include "kinematics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "machine.h"

namespace isolayer::machine {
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
  const auto show = [&](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", angle ? degrees(v) : v);
    return std::string(buf);
  };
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

InverseResult inverse_kinematics(const ToolPose& pose, const std::optional<JointPose>& previous, const MachineOptions& m,
                                 Branch branch) {
  const Eigen::Vector3d a = pose.axis.normalized();
  const Eigen::Vector3d u = tilt_axis(m), w = u.cross(Eigen::Vector3d::UnitZ());
  const double theta = std::acos(std::clamp(a.z(), -1.0, 1.0));
  const JointPose prev = previous.value_or(JointPose{});
  InverseResult result;
  // Physical rotary angles to try: the two exact solutions, or the held angle near vertical.
  std::vector<double> rotary;
  if (theta < m.singular_angle) {
    result.singular = true;
    double c = m.rotary_direction * prev.rotary;
    // A branch asked for here: the held angle, or half a turn from it where that gives the
    // tilt the sign asked for (the same half turn of the head about the axis as between the
    // two solutions elsewhere; a travel may make it, a stroke never asks).
    if (branch != Branch::nearest) {
      const double t = std::atan2(-(Eigen::AngleAxisd(c, Eigen::Vector3d::UnitZ()) * a).dot(w), a.z());
      if (t != 0 && (t > 0) != (branch == Branch::positive)) c += std::numbers::pi;
    }
    rotary.push_back(c);
  } else {
    // Rz(c) must turn the axis's horizontal part onto -w (tilt +θ) or +w (tilt -θ), since the
    // tilt by t takes cos t Z - sin t w onto Z.
    const double phi = std::atan2(a.y(), a.x()), psi = std::atan2(w.y(), w.x());
    if (branch != Branch::negative) rotary.push_back(psi + std::numbers::pi - phi);  // physical tilt +θ
    if (branch != Branch::positive) rotary.push_back(psi - phi);                      // -θ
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

MachineOptions table_options(const TableAxes& t) {
  constexpr double deg = std::numbers::pi / 180;
  MachineOptions m;
  m.kind = t.kinematics == "ac" ? TableKind::AC : TableKind::BC;
  m.letters = "XYZ" + t.tilt_letter + t.rotary_letter;
  m.tilt_center = t.tilt_center;
  m.rotary_center = t.rotary_center;
  m.tilt_min = t.tilt_min_deg * deg, m.tilt_max = t.tilt_max_deg * deg;
  m.rotary_min = t.rotary_min_deg * deg, m.rotary_max = t.rotary_max_deg * deg;
  m.linear_min = t.linear_min, m.linear_max = t.linear_max;
  m.tilt_direction = t.tilt_direction;
  m.rotary_direction = t.rotary_direction;
  m.singular_angle = t.singular_deg * deg;
  return m;
}

namespace {
// The tool frame's x axis in the part frame for the controller's angles: R^T X.
Eigen::Vector3d x_axis(double tilt, double rotary, const MachineOptions& m) {
  return table_rotation(m.tilt_direction * tilt, m.rotary_direction * rotary, m).transpose() * Eigen::Vector3d::UnitX();
}
}  // namespace

HeadPose head_pose(const JointPose& j, const MachineOptions& m) {
  const ToolPose p = forward_kinematics(j, m);
  return {p.tip, p.axis, x_axis(j.tilt, j.rotary, m)};
}

Branch branch_of(const JointPose& j, const MachineOptions& m) {
  return m.tilt_direction * j.tilt >= 0 ? Branch::positive : Branch::negative;
}

std::vector<ToolPose> tool_poses(const std::vector<Eigen::Vector3d>& tips, const std::vector<Eigen::Vector3d>& axes) {
  std::vector<ToolPose> poses;
  poses.reserve(tips.size());
  for (std::size_t i = 0; i < tips.size(); ++i) poses.push_back({tips[i], axes[i].normalized()});
  return poses;
}

JointPose turned(const JointPose& previous, int turns) {
  JointPose j = previous;
  j.rotary += turns * kTwoPi;
  return j;
}

TableMotion table_motion(const std::vector<ToolPose>& poses, const std::optional<JointPose>& previous,
                         const MachineOptions& m, const std::vector<Branch>& branches, const std::vector<int>& turns) {
  TableMotion out;
  std::optional<JointPose> prev = previous;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (!turns.empty() && turns[k] != 0) prev = turned(prev.value_or(JointPose{}), turns[k]);
    const InverseResult r = inverse_kinematics(poses[k], prev, m, branches.empty() ? Branch::nearest : branches[k]);
    if (!r.joints) {
      out.failed = k;
      out.problem = r.problem;
      return out;
    }
    out.singular += r.singular;
    out.joints.push_back(*r.joints);
    // The tip as given (forward kinematics would give it back to rounding).
    out.poses.push_back({poses[k].tip, forward_kinematics(*r.joints, m).axis, x_axis(r.joints->tilt, r.joints->rotary, m)});
    prev = r.joints;
  }
  return out;
}

int unwinding_turns(const std::vector<ToolPose>& poses, const std::optional<JointPose>& previous, const MachineOptions& m,
                    const std::vector<Branch>& branches) {
  // The stroke as continuity prints it with no rotary limit: its angles' range.
  MachineOptions unlimited = m;
  unlimited.rotary_min = -std::numeric_limits<double>::infinity();
  unlimited.rotary_max = std::numeric_limits<double>::infinity();
  const TableMotion t = table_motion(poses, previous, unlimited, branches);
  if (t.failed || t.joints.empty()) return 0;
  double lo = t.joints.front().rotary, hi = lo;
  for (const JointPose& j : t.joints) lo = std::min(lo, j.rotary), hi = std::max(hi, j.rotary);
  if (lo >= m.rotary_min && hi <= m.rotary_max) return 0;
  if (hi - lo > m.rotary_max - m.rotary_min) return 0;
  const int turns = hi > m.rotary_max ? -static_cast<int>(std::ceil((hi - m.rotary_max) / kTwoPi))
                                      : static_cast<int>(std::ceil((m.rotary_min - lo) / kTwoPi));
  return lo + turns * kTwoPi >= m.rotary_min && hi + turns * kTwoPi <= m.rotary_max ? turns : 0;
}

bool singular_axis(const Eigen::Vector3d& axis, const MachineOptions& m) {
  return std::acos(std::clamp(axis.normalized().z(), -1.0, 1.0)) < m.singular_angle;
}

bool clear_in(std::uint8_t clear, Branch branch) {
  if (branch == Branch::nearest) return clear != 0;
  return (clear & (branch == Branch::positive ? 1u : 2u)) != 0;
}

StrokeSolution stroke_solution(const std::vector<Eigen::Vector3d>& axes, const std::vector<std::uint8_t>& clear,
                               const MachineOptions& m, Branch prefer) {
  const std::size_t n = axes.size();
  const auto unclear = [&](const std::vector<Branch>& b) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n && !clear.empty(); ++i) bad += !clear_in(clear[i], b[i]);
    return bad;
  };
  StrokeSolution out;
  out.branches.assign(n, Branch::nearest);
  std::size_t f = 0;
  while (f < n && singular_axis(axes[f], m)) ++f;
  if (f == n) {  // held throughout: the swept head was checked
    out.solved = true;
    out.unclear = unclear(out.branches);
    return out;
  }
  // The solution alone matters, not the turn it is unwrapped to nor where the tip goes.
  MachineOptions free = m;
  free.rotary_min = -std::numeric_limits<double>::infinity(), free.rotary_max = std::numeric_limits<double>::infinity();
  free.linear_min.setConstant(-std::numeric_limits<double>::infinity());
  free.linear_max.setConstant(std::numeric_limits<double>::infinity());
  std::vector<ToolPose> poses;
  for (const Eigen::Vector3d& a : axes) poses.push_back({Eigen::Vector3d::Zero(), a.normalized()});
  const Branch first = prefer == Branch::negative ? Branch::negative : Branch::positive;
  const Branch other = first == Branch::positive ? Branch::negative : Branch::positive;
  for (const Branch start : {first, other}) {
    const InverseResult at = inverse_kinematics(poses[f], std::nullopt, free, start);
    if (!at.joints) continue;  // beyond the tilt limits
    std::vector<Branch> forced(n, Branch::nearest);
    forced[f] = start;
    const TableMotion t = table_motion(poses, at.joints, free, forced);  // held at pose f's angle before it
    if (t.failed) continue;
    std::vector<Branch> b(n, Branch::nearest);
    for (std::size_t i = f; i < n; ++i)
      if (!singular_axis(axes[i], m)) b[i] = branch_of(t.joints[i], m);
    const std::size_t bad = unclear(b);
    if (!out.solved || bad < out.unclear) out.branches = std::move(b), out.unclear = bad, out.solved = true;
  }
  if (!out.solved) out.unclear = unclear(out.branches);
  return out;
}

std::optional<Eigen::Vector3d> branch_x_axis(const Eigen::Vector3d& axis, Branch branch, const MachineOptions& m) {
  const Eigen::Vector3d a = axis.normalized();
  if (singular_axis(a, m)) return std::nullopt;
  // The solution alone matters, not the turn it is unwrapped to: no rotary limits, no tip.
  MachineOptions free = m;
  free.rotary_min = -std::numeric_limits<double>::infinity(), free.rotary_max = std::numeric_limits<double>::infinity();
  free.linear_min.setConstant(-std::numeric_limits<double>::infinity());
  free.linear_max.setConstant(std::numeric_limits<double>::infinity());
  const InverseResult r = inverse_kinematics({Eigen::Vector3d::Zero(), a}, std::nullopt, free, branch);
  if (!r.joints) return std::nullopt;
  return x_axis(r.joints->tilt, r.joints->rotary, m);
}

HeadPose table_between(const Eigen::Vector3d& tip_a, const Eigen::Vector3d& tip_b, const JointPose& a, const JointPose& b,
                       double s, const MachineOptions& m) {
  const double tilt = a.tilt + s * (b.tilt - a.tilt), rotary = a.rotary + s * (b.rotary - a.rotary);
  const Eigen::Matrix3d Rt = table_rotation(m.tilt_direction * tilt, m.rotary_direction * rotary, m).transpose();
  return {(1 - s) * tip_a + s * tip_b, Rt * Eigen::Vector3d::UnitZ(), Rt * Eigen::Vector3d::UnitX()};
}

double table_turn(const JointPose& a, const JointPose& b) { return std::abs(b.tilt - a.tilt) + std::abs(b.rotary - a.rotary); }

}  // namespace isolayer::machine
