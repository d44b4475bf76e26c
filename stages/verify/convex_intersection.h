#pragma once
// Whether two convex solids share a point, by the Gilbert-Johnson-Keerthi iteration on their
// Minkowski difference A - B: the solids intersect exactly when the difference holds the
// origin, and a solid enters only through its support function (the point of the solid that
// lies farthest along a direction). The verifier uses it to test a bead edge's support cone
// against the exact boxes of earlier beads, where voxel centres would blur the test by a voxel.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace isolayer::verify {

namespace detail {

// The simplex of Minkowski-difference points, newest first, and the step of GJK that keeps the
// feature of the simplex nearest the origin and turns the search direction towards it.
struct Simplex {
  std::array<Eigen::Vector3d, 4> p;
  int n = 0;
  void push_front(const Eigen::Vector3d& a) {
    for (int i = n; i > 0; --i) p[std::size_t(i)] = p[std::size_t(i - 1)];
    p[0] = a;
    ++n;
  }
  void set(std::initializer_list<Eigen::Vector3d> points) {
    n = 0;
    for (const Eigen::Vector3d& q : points) p[std::size_t(n++)] = q;
  }
};

// True when the origin lies on the simplex (touching counts as intersecting).
bool next_simplex(Simplex& s, Eigen::Vector3d& direction);

}  // namespace detail

// @param support_a, support_b callables taking a direction (not necessarily unit) and returning
//        the point of solid A (B) farthest along it, in one frame, mm
// @param guess a first search direction, for example the difference of the two centres
// @param max_iterations the iteration cap: convex solids that meet or nearly meet can cycle on a
//        curved surface; a capped run counts as touching (the test errs towards "intersects")
// @return whether the two solids share a point (touching included)
template <class SupportA, class SupportB>
bool convex_solids_intersect(const SupportA& support_a, const SupportB& support_b, Eigen::Vector3d guess,
                             int max_iterations = 48) {
  if (guess.squaredNorm() == 0) guess = Eigen::Vector3d::UnitX();
  auto support = [&](const Eigen::Vector3d& d) -> Eigen::Vector3d { return support_a(d) - support_b(-d); };
  detail::Simplex s;
  s.push_front(support(guess));
  Eigen::Vector3d d = -s.p[0];
  for (int it = 0; it < max_iterations; ++it) {
    if (d.squaredNorm() == 0) return true;  // the origin is on the simplex
    const Eigen::Vector3d a = support(d);
    // No point of A - B gets past the origin along d: a separating plane.
    if (a.dot(d) < 0) return false;
    s.push_front(a);
    if (detail::next_simplex(s, d)) return true;
  }
  return true;
}

}  // namespace isolayer::verify
