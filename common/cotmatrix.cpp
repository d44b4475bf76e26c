#include "cotmatrix.h"

#include <Eigen/Geometry>
#include <vector>

#include "mesh_geometry.h"

namespace isolayer {

Eigen::SparseMatrix<double> cotmatrix(const TriangleMesh& m) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(m.F.rows()) * 12);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k is opposite edge (i, j).
      const int i = m.F(f, (k + 1) % 3), j = m.F(f, (k + 2) % 3), o = m.F(f, k);
      const Eigen::Vector3d a = m.V.row(i) - m.V.row(o), b = m.V.row(j) - m.V.row(o);
      const double cross = a.cross(b).norm();
      const double w = cross > 0 ? 0.5 * a.dot(b) / cross : 0.0;  // cot(angle) / 2
      t.emplace_back(i, j, -w);
      t.emplace_back(j, i, -w);
      t.emplace_back(i, i, w);
      t.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> K(m.V.rows(), m.V.rows());
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

Eigen::SparseMatrix<double> cotmatrix(const IntrinsicTriangulation& m, Eigen::Index n) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(m.F.rows()) * 12);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = m.F(f, (k + 1) % 3), j = m.F(f, (k + 2) % 3);
      const double w = 0.5 * intrinsic_cot(m, f, k);
      t.emplace_back(i, j, -w);
      t.emplace_back(j, i, -w);
      t.emplace_back(i, i, w);
      t.emplace_back(j, j, w);
    }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

Eigen::VectorXd lumped_mass(const IntrinsicTriangulation& m, Eigen::Index n) {
  Eigen::VectorXd M = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) M(m.F(f, k)) += intrinsic_area(m, f) / 3.0;
  return M;
}

Eigen::VectorXd lumped_mass(const TriangleMesh& m) {
  Eigen::VectorXd M = Eigen::VectorXd::Zero(m.V.rows());
  const Eigen::VectorXd A = face_areas(m);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) M(m.F(f, k)) += A(f) / 3.0;
  return M;
}

}  // namespace isolayer
