#include "pca.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace isolayer {

PrincipalFrame principal_frame(const Points3& points) {
  PrincipalFrame f;
  if (points.rows() == 0) return f;
  f.centroid = points.colwise().mean().transpose();
  const Eigen::MatrixXd centred = points.rowwise() - f.centroid.transpose();
  const Eigen::Matrix3d cov = centred.transpose() * centred / static_cast<double>(points.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  f.dp = eig.eigenvectors().col(0);
  f.d2 = eig.eigenvectors().col(1);
  f.d1 = eig.eigenvectors().col(2);
  f.variances = {eig.eigenvalues()(2), eig.eigenvalues()(1), eig.eigenvalues()(0)};
  // A deterministic sign: d1 and dp point towards their positive largest component.
  const auto canonical = [](Eigen::Vector3d& v) {
    Eigen::Index k;
    v.cwiseAbs().maxCoeff(&k);
    if (v(k) < 0) v = -v;
  };
  canonical(f.d1);
  canonical(f.dp);
  f.d2 = f.dp.cross(f.d1);
  return f;
}

}  // namespace isolayer
