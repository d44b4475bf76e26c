#include "head_clearance.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace isolayer::path {

namespace {

using Vec3 = Eigen::Vector3d;

// A piece of the cone in its own frame (height z along the axis from the tip, radius r from
// the axis, angle t about it): z in [z0, z1], r in [r0, r1], t in [t0, t1]. A whole disc
// (r0 = 0, t1 - t0 = 2π) is centred on the axis; a sector spans at most π, so that the
// farthest point of it from its centre is one of its four corners.
struct Piece {
  double z0, z1, r0, r1, t0, t1;
  bool disc;
};

// Initial slabs about 1 mm high: their balls reach little beyond the cone, so a pose far from
// material is proved clear by one query per slab.
constexpr double kSlab = 1.0;
// A pose whose pieces keep touching material up to this many is a hit without going on (a
// surface grazing the cone over a large area); it is never taken as clear.
constexpr int kMaxPieces = 1024;

}  // namespace

HeadClearance::HeadClearance(std::vector<const part::TriangleHierarchy*> before, const HeadCone& head)
    : before_(std::move(before)), head_(head) {
  if (!(head.tip_radius > 0) || !(head.length > 0) || !(head.resolution > 0) || !(head.tolerance >= 0) ||
      !(head.half_angle >= 0 && head.half_angle < std::numbers::pi / 2))
    throw std::invalid_argument("HeadClearance: tip radius, length and resolution must be positive, the tolerance "
                                "not negative, the half-angle in [0, 90°)");
  tip_radius_ = std::max(0.0, head.tip_radius - head.tolerance);
  tan_half_ = std::tan(head.half_angle);
  cos_half_ = std::cos(head.half_angle);
}

bool HeadClearance::touches(const Vec3& c, double radius) const {
  const double r2 = radius * radius;
  for (const part::TriangleHierarchy* t : near_) {
    if (!(t->box().squaredExteriorDistance(c) < r2)) continue;
    ++queries_;
    if (t->any_within(c, radius)) return true;
  }
  return false;
}

HeadHit HeadClearance::check(const Vec3& tip, const Vec3& axis_in) const {
  const Vec3 a = axis_in.normalized();
  const double L = head_.length;
  const auto R = [&](double z) { return tip_radius_ + z * tan_half_; };

  // The plate: the lowest point of the cone is on the rim of its tip or its top disc.
  const double drop = std::sqrt(std::max(0.0, 1 - a.z() * a.z()));
  if (std::min(tip.z() - tip_radius_ * drop, tip.z() + L * a.z() - R(L) * drop) < 0) return HeadHit::plate;

  // The printed surfaces within reach of any point of the cone.
  const Vec3 mid = tip + 0.5 * L * a;
  const double reach2 = 0.25 * L * L + R(L) * R(L);
  near_.clear();
  for (const part::TriangleHierarchy* t : before_)
    if (t->box().squaredExteriorDistance(mid) < reach2) near_.push_back(t);
  if (near_.empty()) return HeadHit::none;

  const Vec3 u = a.unitOrthogonal(), v = a.cross(u);
  std::vector<Piece> stack;
  const int slabs = std::max(1, int(std::ceil(L / kSlab - 1e-9)));
  for (int k = 0; k < slabs; ++k) {  // the top slab first: a neighbour's material meets the cone's wide end
    const double z0 = L * k / slabs, z1 = L * (k + 1) / slabs;
    stack.push_back({z0, z1, 0, R(z1), 0, 2 * std::numbers::pi, true});
  }
  int pieces = 0;
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    if (!(p.r1 > p.r0)) continue;
    const double zm = 0.5 * (p.z0 + p.z1), hz = 0.5 * (p.z1 - p.z0);
    Vec3 centre;
    double planar, rm = 0;
    if (p.disc) {
      centre = tip + zm * a;
      planar = p.r1;
    } else {
      const double tm = 0.5 * (p.t0 + p.t1);
      rm = 0.5 * (p.r0 + p.r1);
      centre = tip + zm * a + rm * (std::cos(tm) * u + std::sin(tm) * v);
      double far2 = 0;
      for (const double r : {p.r0, p.r1})
        for (const double t : {p.t0, p.t1}) far2 = std::max(far2, rm * rm + r * r - 2 * rm * r * std::cos(t - tm));
      planar = std::sqrt(far2);
    }
    const double bound = std::sqrt(planar * planar + hz * hz);
    if (!touches(centre, bound)) continue;
    if (bound <= head_.resolution || ++pieces > kMaxPieces) return HeadHit::material;
    // The ball inscribed in the cone about the piece's centre: material in it is in the cone,
    // a hit found without refining further.
    const double inner = std::min({zm, L - zm, (R(zm) - rm) * cos_half_});
    if (inner > 0 && touches(centre, inner)) return HeadHit::material;
    if (p.disc) {
      for (int q = 0; q < 4; ++q)
        stack.push_back({p.z0, p.z1, 0, p.r1, q * std::numbers::pi / 2, (q + 1) * std::numbers::pi / 2, false});
      continue;
    }
    const double dz = p.z1 - p.z0, dr = p.r1 - p.r0, arc = p.r1 * (p.t1 - p.t0);
    Piece lo = p, hi = p;
    if (dz >= dr && dz >= arc) {
      lo.z1 = hi.z0 = zm;
      lo.r1 = std::min(p.r1, R(zm));  // the lower half of the slab is narrower
    } else if (dr >= arc) {
      lo.r1 = hi.r0 = 0.5 * (p.r0 + p.r1);
    } else {
      lo.t1 = hi.t0 = 0.5 * (p.t0 + p.t1);
    }
    stack.push_back(hi);
    stack.push_back(lo);
  }
  return HeadHit::none;
}

}  // namespace isolayer::path
