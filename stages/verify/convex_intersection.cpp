#include "convex_intersection.h"

namespace isolayer::verify::detail {

namespace {

bool towards(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.dot(b) > 0; }

// The segment a (newest), b: the origin is beyond a (keep a alone) or beside the segment (search
// perpendicular to it, towards the origin).
bool segment(Simplex& s, Eigen::Vector3d& d) {
  const Eigen::Vector3d a = s.p[0], b = s.p[1], ab = b - a, ao = -a;
  if (towards(ab, ao)) {
    d = ab.cross(ao).cross(ab);
    // The origin on the segment's line, between its ends.
    if (d.squaredNorm() <= 1e-30 * ab.squaredNorm() * ao.squaredNorm()) return true;
  } else {
    s.set({a});
    d = ao;
  }
  return false;
}

// The triangle a (newest), b, c: the origin lies beside edge ac, beside edge ab, or above or
// below the triangle's face (the face kept, wound so that d is its normal).
bool triangle(Simplex& s, Eigen::Vector3d& d) {
  const Eigen::Vector3d a = s.p[0], b = s.p[1], c = s.p[2];
  const Eigen::Vector3d ab = b - a, ac = c - a, ao = -a, abc = ab.cross(ac);
  if (towards(abc.cross(ac), ao)) {
    if (towards(ac, ao)) {
      s.set({a, c});
      d = ac.cross(ao).cross(ac);
      return false;
    }
    s.set({a, b});
    return segment(s, d);
  }
  if (towards(ab.cross(abc), ao)) {
    s.set({a, b});
    return segment(s, d);
  }
  const double side = abc.dot(ao);
  if (side == 0) return true;  // the origin in the face itself
  if (side > 0) {
    d = abc;
  } else {
    s.set({a, c, b});
    d = -abc;
  }
  return false;
}

// The tetrahedron a (newest), b, c, d (bcd the previous face, wound towards a): the origin is
// beyond one of the three faces through a, or inside.
bool tetrahedron(Simplex& s, Eigen::Vector3d& d) {
  const Eigen::Vector3d a = s.p[0], b = s.p[1], c = s.p[2], e = s.p[3];
  const Eigen::Vector3d ab = b - a, ac = c - a, ae = e - a, ao = -a;
  if (towards(ab.cross(ac), ao)) {
    s.set({a, b, c});
    return triangle(s, d);
  }
  if (towards(ac.cross(ae), ao)) {
    s.set({a, c, e});
    return triangle(s, d);
  }
  if (towards(ae.cross(ab), ao)) {
    s.set({a, e, b});
    return triangle(s, d);
  }
  return true;
}

}  // namespace

bool next_simplex(Simplex& s, Eigen::Vector3d& d) {
  switch (s.n) {
    case 2: return segment(s, d);
    case 3: return triangle(s, d);
    default: return tetrahedron(s, d);
  }
}

}  // namespace isolayer::verify::detail
