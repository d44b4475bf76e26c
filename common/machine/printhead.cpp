#include "printhead.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace isolayer::machine {

using Vec3 = Eigen::Vector3d;

std::vector<Frustum> swept_envelope(const Printhead& h) {
  const NozzleCone& n = h.nozzle;
  if (!(n.tip_radius > 0) || !(n.length > 0) || !(n.half_angle >= 0 && n.half_angle < std::numbers::pi / 2))
    throw std::invalid_argument("printhead: the nozzle cone needs a positive tip radius and length and a half-angle in [0°, 90°)");
  std::vector<Frustum> out{{0, n.length, n.tip_radius, n.tip_radius + n.length * std::tan(n.half_angle)}};
  if (h.block) {
    const HeaterBlock& b = *h.block;
    if (!(b.size.minCoeff() > 0)) throw std::invalid_argument("printhead: the heater block needs positive edges");
    // The farthest corner of its footprint from the axis: |centre| + half-diagonal, per coordinate.
    const double x = std::abs(b.centre.x()) + 0.5 * b.size.x(), y = std::abs(b.centre.y()) + 0.5 * b.size.y();
    const double r = std::hypot(x, y);
    out.push_back({b.centre.z() - 0.5 * b.size.z(), b.centre.z() + 0.5 * b.size.z(), r, r});
  }
  if (h.carriage) {
    const Carriage& c = *h.carriage;
    if (!(c.radius > 0) || !(c.top > c.bottom))
      throw std::invalid_argument("printhead: the carriage needs a positive radius and its top above its bottom");
    const double r = c.radius + c.offset.norm();
    out.push_back({c.bottom, c.top, r, r});
  }
  return out;
}

double reach(const std::vector<Frustum>& envelope) {
  double r = 0;
  for (const Frustum& f : envelope)
    for (const double z : {f.z0, f.z1}) r = std::max(r, std::hypot(z, f.radius(z)));
  return r;
}

HeadPose interpolate(const HeadPose& a, const HeadPose& b, double s) {
  HeadPose p;
  p.tip = (1 - s) * a.tip + s * b.tip;
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(a.axis, b.axis);
  p.axis = (Eigen::Quaterniond::Identity().slerp(s, turn) * a.axis).normalized();
  return p;
}

namespace {
// A frustum eroded by t: the caps move in by t, the side by t along its normal, i.e. the
// radius shrinks by t / cos(slant) at every height. False where nothing is left of it.
template <class Solid>
bool erode(const Frustum& f, double t, Solid& s) {
  const double slope = (f.r1 - f.r0) / (f.z1 - f.z0);
  const double cos_slant = 1 / std::sqrt(1 + slope * slope);
  s.cos_slant = cos_slant;
  s.eroded.z0 = f.z0 + t, s.eroded.z1 = f.z1 - t;
  if (!(s.eroded.z1 > s.eroded.z0)) return false;  // thinner than twice the tolerance: nothing left of it
  s.eroded.r0 = f.radius(s.eroded.z0) - t / cos_slant;
  s.eroded.r1 = f.radius(s.eroded.z1) - t / cos_slant;
  if (!(std::max(s.eroded.r0, s.eroded.r1) > 0)) return false;
  if (s.eroded.r0 < 0 || s.eroded.r1 < 0) {  // a cone eroded past its apex: cut where the radius is 0
    const double z = s.eroded.z0 + (0 - s.eroded.r0) / ((s.eroded.r1 - s.eroded.r0) / (s.eroded.z1 - s.eroded.z0));
    (s.eroded.r0 < 0 ? s.eroded.z0 : s.eroded.z1) = z;
    (s.eroded.r0 < 0 ? s.eroded.r0 : s.eroded.r1) = 0;
  }
  // First pieces about 1 mm high for a slim solid (their balls reach little beyond it, so a
  // pose far from material is proved clear by one query each); as high as the solid is wide
  // for a wide one.
  s.slab = std::max(1.0, std::min(s.eroded.r0, s.eroded.r1));
  return true;
}
}  // namespace

HeadChecker::HeadChecker(const Printhead& head, const HeadCheckOptions& o) : envelope_(swept_envelope(head)), options_(o) {
  if (!(o.resolution > 0) || !(o.tolerance >= 0) || o.max_pieces < 1)
    throw std::invalid_argument("head check: the resolution must be positive, the tolerance not negative");
  reach_ = machine::reach(envelope_);
  const double t = o.tolerance;
  for (const Frustum& f : envelope_)
    if (Solid s; erode(f, t, s)) swept_.push_back(s);
  // The real solids: the nozzle (its own solid of revolution), the block as a box, the carriage
  // about its own axis.
  if (Solid s; erode(envelope_.front(), t, s)) oriented_.push_back(s);
  if (head.block) {
    Solid s;
    s.box = true;
    s.lo = head.block->centre - 0.5 * head.block->size + Vec3::Constant(t);
    s.hi = head.block->centre + 0.5 * head.block->size - Vec3::Constant(t);
    if ((s.hi - s.lo).minCoeff() > 0) oriented_.push_back(s);
  }
  if (head.carriage) {
    const Carriage& c = *head.carriage;
    Solid s;
    s.offset = c.offset;
    if (erode(Frustum{c.bottom, c.top, c.radius, c.radius}, t, s)) oriented_.push_back(s);
  }
  if (swept_.empty() || oriented_.empty()) throw std::invalid_argument("head check: the tolerance leaves nothing of the head");
}

double HeadChecker::drop(const Vec3& axis) const {
  const double c = axis.normalized().z(), side = std::sqrt(std::max(0.0, 1 - c * c));
  double d = 0;
  for (const Frustum& f : envelope_)  // the lowest point of a frustum is on the rim of one of its caps
    for (const double z : {f.z0, f.z1}) d = std::max(d, f.radius(z) * side - z * c);
  return d;
}

int HeadChecker::sweep_steps(const HeadPose& a, const HeadPose& b, double sweep_tolerance, std::optional<double> turn) const {
  const double angle = turn ? *turn : std::atan2(a.axis.cross(b.axis).norm(), a.axis.dot(b.axis));
  const double travel = (b.tip - a.tip).norm() + reach_ * angle;
  return std::max(1, static_cast<int>(std::ceil(travel / (2 * sweep_tolerance) - 1e-12)));
}

HeadChecker::Posed HeadChecker::at(const HeadPose& pose) const {
  Posed p;
  p.checker_ = this;
  p.pose_ = {pose.tip, pose.axis.normalized(), pose.x};
  return p;
}

namespace {
// The tool frame's x and y axes in the part frame at a pose: the pose's own, or any pair
// normal to the axis for the swept head.
std::pair<Vec3, Vec3> radial_axes(const HeadPose& pose, const Vec3& axis) {
  const Vec3 u = pose.x ? Vec3(*pose.x) : axis.unitOrthogonal();
  return {u, axis.cross(u)};
}
}  // namespace

bool HeadChecker::Posed::contains(const Vec3& p) const {
  const auto [u, v] = radial_axes(pose_, pose_.axis);
  const Vec3 d = p - pose_.tip;
  const Vec3 local(d.dot(u), d.dot(v), d.dot(pose_.axis));
  for (const Solid& s : checker_->solids(pose_)) {
    if (s.box) {
      if ((local.array() >= s.lo.array()).all() && (local.array() <= s.hi.array()).all()) return true;
      continue;
    }
    const double z = local.z();
    if (z < s.eroded.z0 || z > s.eroded.z1) continue;
    const double r = s.eroded.radius(z);
    if ((local.head<2>() - s.offset).squaredNorm() <= r * r) return true;
  }
  return false;
}

bool HeadChecker::Posed::may_touch(const Vec3& c, double radius) const {
  const auto [u, v] = radial_axes(pose_, pose_.axis);
  const Vec3 d = c - pose_.tip;
  const Vec3 local(d.dot(u), d.dot(v), d.dot(pose_.axis));
  for (const Solid& s : checker_->solids(pose_)) {
    if (s.box) {  // the distance to the box
      const Vec3 out = (s.lo - local).cwiseMax(local - s.hi).cwiseMax(0.0);
      if (out.norm() <= radius) return true;
      continue;
    }
    const double z = local.z(), radial = (local.head<2>() - s.offset).norm();
    if (z < s.eroded.z0 - radius || z > s.eroded.z1 + radius) continue;
    // Beside the side, the distance to it is (radial - R)·cos(slant); with the height clamped
    // to the solid and its caps ignored this is never more than the true distance.
    const double r = s.eroded.radius(std::clamp(z, s.eroded.z0, s.eroded.z1));
    if (radial <= r || (radial - r) * s.cos_slant <= radius) return true;
  }
  return false;
}

namespace {
// A piece of a solid. Of a solid of revolution, in the frame of its axis (height z, radius r
// from the axis, angle t about it): z in [z0, z1], r in [r0, r1], t in [t0, t1]. A whole disc
// (r0 = 0, t1 - t0 = 2π) is centred on the axis; a sector spans at most π/2, so that its
// farthest point from its centre is one of its four corners. Of the box, a sub-box in the tool
// frame: x in [r0, r1], y in [t0, t1], z in [z0, z1].
struct Piece {
  double z0, z1, r0, r1, t0, t1;
  bool disc;
  int solid;
};
}  // namespace

HeadHit HeadChecker::check(const HeadPose& pose, const Obstacles& obstacles, std::size_t* queries) const {
  const Vec3 a = pose.axis.normalized(), tip = pose.tip;
  const auto [u, v] = radial_axes(pose, a);
  const std::vector<Solid>& solids = this->solids(pose);
  std::size_t asked = 0;
  const auto within = [&](const Vec3& c, double r) {
    ++asked;
    return obstacles.within(c, r);
  };
  const auto done = [&](HeadHit h) {
    if (queries) *queries += asked;
    return h;
  };
  std::vector<Piece> stack;
  // The nozzle's slabs last on the stack, i.e. tried first, from its top down: a neighbour's
  // material meets the cone's wide end.
  for (int k = static_cast<int>(solids.size()) - 1; k >= 0; --k) {
    const Solid& s = solids[std::size_t(k)];
    if (s.box) {
      stack.push_back({s.lo.z(), s.hi.z(), s.lo.x(), s.hi.x(), s.lo.y(), s.hi.y(), false, k});
      continue;
    }
    const Frustum& f = s.eroded;
    const int slabs = std::max(1, int(std::ceil((f.z1 - f.z0) / s.slab - 1e-9)));
    for (int j = 0; j < slabs; ++j) {
      const double z0 = f.z0 + (f.z1 - f.z0) * j / slabs, z1 = f.z0 + (f.z1 - f.z0) * (j + 1) / slabs;
      stack.push_back({z0, z1, 0, std::max(f.radius(z0), f.radius(z1)), 0, 2 * std::numbers::pi, true, k});
    }
  }
  int pieces = 0;
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    const Solid& s = solids[std::size_t(p.solid)];
    const double zm = 0.5 * (p.z0 + p.z1), hz = 0.5 * (p.z1 - p.z0);
    if (s.box) {
      // A sub-box: its ball is the half-diagonal's; inscribed in the box about its centre, the
      // ball up to the nearest face of the solid.
      const Vec3 lo(p.r0, p.t0, p.z0), hi(p.r1, p.t1, p.z1), mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
      const Vec3 centre = tip + mid.x() * u + mid.y() * v + mid.z() * a;
      const double bound = half.norm();
      const HeadHit near = within(centre, bound);
      if (near == HeadHit::none) continue;
      if (2 * bound <= options_.resolution || ++pieces > options_.max_pieces) return done(near);
      const double inner = std::min((mid - s.lo).minCoeff(), (s.hi - mid).minCoeff());
      if (inner > 0)
        if (const HeadHit in = within(centre, inner); in != HeadHit::none) return done(in);
      Eigen::Index longest;
      half.maxCoeff(&longest);
      Piece l = p, h = p;
      double* lo_end[3] = {&l.r1, &l.t1, &l.z1};
      double* hi_start[3] = {&h.r0, &h.t0, &h.z0};
      *lo_end[longest] = *hi_start[longest] = mid[longest];
      stack.push_back(h);
      stack.push_back(l);
      continue;
    }
    const Frustum& f = s.eroded;
    const double widest = std::max(f.radius(p.z0), f.radius(p.z1));
    if (!(p.r1 > p.r0) || !(p.r0 < widest)) continue;  // nothing of the solid in it
    const Vec3 axis_point = tip + s.offset.x() * u + s.offset.y() * v;  // where the solid's own axis leaves the tip's plane
    Vec3 centre;
    double planar, rm = 0;
    if (p.disc) {
      centre = axis_point + zm * a;
      planar = p.r1;
    } else {
      const double tm = 0.5 * (p.t0 + p.t1);
      rm = 0.5 * (p.r0 + p.r1);
      centre = axis_point + zm * a + rm * (std::cos(tm) * u + std::sin(tm) * v);
      double far2 = 0;
      for (const double r : {p.r0, p.r1})
        for (const double t : {p.t0, p.t1}) far2 = std::max(far2, rm * rm + r * r - 2 * rm * r * std::cos(t - tm));
      planar = std::sqrt(far2);
    }
    const double bound = std::sqrt(planar * planar + hz * hz);
    const HeadHit near = within(centre, bound);
    if (near == HeadHit::none) continue;
    // The piece meets the solid, so what touches its ball lies within 2·bound of the solid.
    if (2 * bound <= options_.resolution || ++pieces > options_.max_pieces) return done(near);
    // The ball inscribed in the solid about the piece's centre: what is in it is in the solid.
    const double inner = std::min({zm - f.z0, f.z1 - zm, (f.radius(zm) - rm) * s.cos_slant});
    if (inner > 0)
      if (const HeadHit in = within(centre, inner); in != HeadHit::none) return done(in);
    if (p.disc) {
      for (int q = 0; q < 4; ++q)
        stack.push_back({p.z0, p.z1, 0, p.r1, q * std::numbers::pi / 2, (q + 1) * std::numbers::pi / 2, false, p.solid});
      continue;
    }
    const double dz = p.z1 - p.z0, dr = p.r1 - p.r0, arc = p.r1 * (p.t1 - p.t0);
    Piece lo = p, hi = p;
    if (dz >= dr && dz >= arc) {
      lo.z1 = hi.z0 = zm;
      lo.r1 = std::min(p.r1, std::max(f.radius(lo.z0), f.radius(lo.z1)));  // a half of a cone's slab is narrower
      hi.r1 = std::min(p.r1, std::max(f.radius(hi.z0), f.radius(hi.z1)));
    } else if (dr >= arc) {
      lo.r1 = hi.r0 = 0.5 * (p.r0 + p.r1);
    } else {
      lo.t1 = hi.t0 = 0.5 * (p.t0 + p.t1);
    }
    stack.push_back(hi);
    stack.push_back(lo);
  }
  return done(HeadHit::none);
}

}  // namespace isolayer::machine
