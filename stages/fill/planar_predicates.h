#pragma once
// Small predicates on plane points for the triangulators (tolerances explicit).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace isolayer::fill::planar {

using Vec2 = Eigen::Vector2d;

// Angles within this of 0 or of a wedge's opening count as on its side, not inside it.
inline constexpr double kAngleEps = 1e-9;

inline double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }
inline double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }

// Angle swept counter-clockwise from direction u to direction v, in [0, 2π).
inline double ccw_angle(const Vec2& u, const Vec2& v) {
  const double a = std::atan2(cross(u, v), u.dot(v));
  return a < 0 ? a + 2 * std::numbers::pi : a;
}

inline Vec2 rotate(const Vec2& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * u.x() - s * u.y(), s * u.x() + c * u.y()};
}

inline double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Which side of the line a→b the point p is on: +1 left, -1 right, 0 within eps of the line.
inline int side(const Vec2& a, const Vec2& b, const Vec2& p, double eps) {
  const double len = (b - a).norm();
  const double d = len > 0 ? orient(a, b, p) / len : 0.0;
  return d > eps ? 1 : (d < -eps ? -1 : 0);
}

// p, known to be on the line a→b, lies between a and b (eps either way).
inline bool within_segment(const Vec2& p, const Vec2& a, const Vec2& b, double eps) {
  const Vec2 d = b - a;
  const double len = d.norm();
  return (p - a).dot(d) >= -eps * len && (p - b).dot(-d) >= -eps * len;
}

// Closed segments p1p2 and q1q2 cross or touch (within eps).
inline bool segments_touch(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2, double eps) {
  const int s1 = side(p1, p2, q1, eps), s2 = side(p1, p2, q2, eps);
  const int s3 = side(q1, q2, p1, eps), s4 = side(q1, q2, p2, eps);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  return (s1 == 0 && within_segment(q1, p1, p2, eps)) || (s2 == 0 && within_segment(q2, p1, p2, eps)) ||
         (s3 == 0 && within_segment(p1, q1, q2, eps)) || (s4 == 0 && within_segment(p2, q1, q2, eps));
}

// p is inside the counter-clockwise triangle abc or on its sides (within eps).
inline bool in_closed_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double eps) {
  return side(a, b, p, eps) >= 0 && side(b, c, p, eps) >= 0 && side(c, a, p, eps) >= 0;
}

// Direction apex→p lies strictly inside the wedge swept counter-clockwise from apex→from to
// apex→to.
inline bool in_wedge(const Vec2& apex, const Vec2& from, const Vec2& to, const Vec2& p) {
  const double opening = ccw_angle(from - apex, to - apex);
  const double theta = ccw_angle(from - apex, p - apex);
  return theta > kAngleEps && theta < opening - kAngleEps;
}

}  // namespace isolayer::fill::planar
