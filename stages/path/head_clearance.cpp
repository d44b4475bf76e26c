#include "head_clearance.h"

#include <cmath>
#include <limits>

namespace isolayer::path {

using Vec3 = Eigen::Vector3d;

// The obstacles of one pose: the plate, then the surfaces within the head's reach, then the
// patch's own beads printed so far, then the stroke's own laid behind the nozzle.
class HeadClearance::Near final : public machine::Obstacles {
 public:
  Near(const std::vector<const part::TriangleHierarchy*>& near, const machine::BuildPlate& plate, const PrintedBeads* beads,
       const PrintedBeads* own, double own_up_to)
      : near_(near), plate_(plate), beads_(beads), own_(own), own_up_to_(own_up_to) {}
  HeadHit within(const Vec3& c, double radius) const override {
    if (plate_.distance(c) < radius) return HeadHit::plate;
    const double r2 = radius * radius;
    for (const part::TriangleHierarchy* t : near_)
      if (t->box().squaredExteriorDistance(c) < r2 && t->any_within(c, radius)) return HeadHit::material;
    if (beads_ && beads_->any_within(c, radius)) return HeadHit::material;
    if (own_ && own_up_to_ >= 0 && own_->any_within(c, radius, own_up_to_)) return HeadHit::material;
    return HeadHit::none;
  }

 private:
  const std::vector<const part::TriangleHierarchy*>& near_;
  const machine::BuildPlate& plate_;
  const PrintedBeads* beads_;
  const PrintedBeads* own_;
  double own_up_to_;
};

HeadClearance::HeadClearance(std::vector<const part::TriangleHierarchy*> before, const machine::HeadChecker& checker,
                             const machine::BuildPlate& plate, const machine::MachineOptions* table)
    : before_(std::move(before)), checker_(&checker), plate_(plate), table_(table) {}

HeadHit HeadClearance::check_pose(const machine::HeadPose& pose) const {
  // The printed surfaces within reach of any point of the head (a ball about the tip).
  const double reach2 = checker_->reach() * checker_->reach();
  near_.clear();
  for (const part::TriangleHierarchy* t : before_)
    if (t->box().squaredExteriorDistance(pose.tip) < reach2) near_.push_back(t);
  return checker_->check(pose, Near(near_, plate_, printed_, own_, own_up_to_), &queries_);
}

std::array<std::optional<Vec3>, 2> HeadClearance::solution_axes(const Vec3& a) const {
  if (!table_) return {};
  return {machine::branch_x_axis(a, machine::Branch::positive, *table_), machine::branch_x_axis(a, machine::Branch::negative, *table_)};
}

HeadHit HeadClearance::check(const Vec3& tip, const Vec3& axis, machine::Branch branch) const {
  const Vec3 a = axis.normalized();
  auto x = solution_axes(a);
  if (!x[0] && !x[1]) return check_pose({tip, a, std::nullopt});  // the swept head: no orientation known
  if (branch == machine::Branch::positive) x[1].reset();
  if (branch == machine::Branch::negative) x[0].reset();
  HeadHit first = HeadHit::material;  // that solution is beyond the tilt limits
  bool tried = false;
  for (const auto& xb : x) {
    if (!xb) continue;
    const HeadHit h = check_pose({tip, a, *xb});
    if (h == HeadHit::none) return h;
    if (!tried) first = h, tried = true;
  }
  return first;
}

machine::StrokeSolution HeadClearance::stroke_solution(const std::vector<Vec3>& axes, const std::vector<std::uint8_t>& clear) const {
  if (!table_) return {};
  return machine::stroke_solution(axes, clear, *table_);
}

BranchClearance HeadClearance::branches(const Vec3& tip, const Vec3& axis) const {
  const Vec3 a = axis.normalized();
  BranchClearance out;
  out.hit = check_pose({tip, a, std::nullopt});
  if (out.hit == HeadHit::none) return {3, HeadHit::none};  // the swept head holds every turn
  const auto x = solution_axes(a);
  for (int b = 0; b < 2; ++b) {
    if (!x[std::size_t(b)]) continue;  // near vertical (the swept answer stands) or beyond the tilt limits
    const HeadHit h = check_pose({tip, a, *x[std::size_t(b)]});
    if (h == HeadHit::none) out.clear |= std::uint8_t(1u << b);
  }
  if (out.clear) out.hit = HeadHit::none;
  return out;
}

HeadClearance::StrokeMotion HeadClearance::motion(const std::vector<Vec3>& tips, const std::vector<Vec3>& axes,
                                                  const std::vector<machine::Branch>& solutions) const {
  StrokeMotion m;
  if (table_ && solutions.size() == tips.size()) {
    machine::TableMotion t = machine::table_motion(machine::tool_poses(tips, axes), std::nullopt, *table_, solutions);
    if (!t.failed) {
      m.poses = std::move(t.poses);
      m.joints = std::move(t.joints);
      return m;
    }
  }
  for (std::size_t i = 0; i < tips.size(); ++i) m.poses.push_back({tips[i], axes[i].normalized(), std::nullopt});
  return m;
}

HeadHit HeadClearance::check_between(const StrokeMotion& m, std::size_t i) const {
  machine::HeadPose a = m.poses[i - 1], b = m.poses[i];
  const bool table = !m.joints.empty() && !machine::singular_axis(a.axis, *table_) && !machine::singular_axis(b.axis, *table_);
  if (!table) a.x.reset(), b.x.reset();
  const int steps = table ? checker_->sweep_steps(a, b, sweep_tolerance_, machine::table_turn(m.joints[i - 1], m.joints[i]))
                          : checker_->sweep_steps(a, b, sweep_tolerance_);
  for (int k = 1; k < steps; ++k) {
    const double f = double(k) / steps;
    const machine::HeadPose pose =
        table ? machine::table_between(a.tip, b.tip, m.joints[i - 1], m.joints[i], f, *table_) : machine::interpolate(a, b, f);
    if (const HeadHit h = check_pose(pose); h != HeadHit::none) return h;
  }
  return HeadHit::none;
}

}  // namespace isolayer::path
