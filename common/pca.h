#pragma once
// Principal component analysis of a point set (Eq. 6): the centroid and the principal
// directions, the last one (least variance, "most irrelevant") being the projection
// direction d_p of a contour and the thickness direction of Eq. 10.
#include <Eigen/Core>
#include <vector>

#include "mesh.h"

namespace isolayer {

struct PrincipalFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d d1 = Eigen::Vector3d::UnitX();  // largest variance
  Eigen::Vector3d d2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d dp = Eigen::Vector3d::UnitZ();  // least variance (Eq. 6's d_p)
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();  // λ1 >= λ2 >= λ3
  // Coordinates in the (d1, d2) plane through the centroid.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = p - centroid;
    return {q.dot(d1), q.dot(d2)};
  }
  Eigen::Vector3d lift(const Eigen::Vector2d& x) const { return centroid + x(0) * d1 + x(1) * d2; }
  // The twelve numbers artefacts store a frame as: centroid, d1, d2, dp.
  void append_to(std::vector<double>& out) const {
    for (const Eigen::Vector3d* v : {&centroid, &d1, &d2, &dp}) out.insert(out.end(), v->data(), v->data() + 3);
  }
  static PrincipalFrame from(const double* twelve) {
    PrincipalFrame f;
    Eigen::Vector3d* v[4] = {&f.centroid, &f.d1, &f.d2, &f.dp};
    for (int j = 0; j < 4; ++j) *v[j] = Eigen::Map<const Eigen::Vector3d>(twelve + 3 * j);
    return f;
  }
  // Turns dp (and d2) around so the frame stays right-handed: (d1, d2, dp).
  void flip() {
    dp = -dp;
    d2 = -d2;
  }
};

// The frame of the rows of `points` (at least one); right-handed, d1 × d2 = dp.
PrincipalFrame principal_frame(const Points3& points);

}  // namespace isolayer
