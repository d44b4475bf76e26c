#pragma once
// Exact closest points on segments and triangles, the one arithmetic every thickness answer
// of the printed part goes through (grid candidates, descents, tree searches), so that any
// two ways of finding the same triangle give bit-identical distances.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace isolayer::part {

// Closest point to p on the segment [a, b].
inline Eigen::Vector3d closest_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

// Closest point to p on triangle abc: Ericson's Voronoi-region method (Real-Time Collision
// Detection, 5.1.5). Degenerate triangles (zero area or repeated corners) fall back to the
// closest of the three edges.
inline Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;  // vertex region a

  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;  // vertex region b

  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;  // vertex region c

  const double vc = d1 * d4 - d3 * d2;
  const double vb = d5 * d2 - d1 * d6;
  const double va = d3 * d6 - d5 * d4;
  const double sum = va + vb + vc;  // = |ab x ac|^2 >= 0
  const double area_scale = ab.squaredNorm() * ac.squaredNorm();
  if (!(sum > 1e-24 * area_scale) || !std::isfinite(sum)) {
    // Degenerate: the triangle is a segment (or a point).
    const Eigen::Vector3d q[3] = {closest_on_segment(p, a, b), closest_on_segment(p, b, c), closest_on_segment(p, c, a)};
    int best = 0;
    double best_d = (p - q[0]).squaredNorm();
    for (int i = 1; i < 3; ++i) {
      const double d = (p - q[i]).squaredNorm();
      if (d < best_d) best_d = d, best = i;
    }
    return q[best];
  }

  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;  // edge ab
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;  // edge ac
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {                    // edge bc
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return b + w * (c - b);
  }
  const double denom = 1.0 / sum;  // interior
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace isolayer::part
