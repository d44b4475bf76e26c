#include "harmonic.h"

#include <Eigen/SparseCholesky>
#include <stdexcept>

#include "cotmatrix.h"

namespace isolayer::harmonic {

TriangleMesh harmonic_layer(const fill::PlanarMesh& planar, const Points3& position, const std::vector<bool>& on_boundary) {
  TriangleMesh flat;
  const Eigen::Index n = planar.vertices.rows();
  flat.V = Vertices::Zero(n, 3);
  flat.V.leftCols(2) = planar.vertices;
  flat.F = planar.triangles;
  const Eigen::SparseMatrix<double> K = cotmatrix(flat);  // Eq. 8 weights, planar angles

  std::vector<int> free_index(static_cast<std::size_t>(n), -1);
  int free_count = 0;
  for (Eigen::Index v = 0; v < n; ++v)
    if (!on_boundary[static_cast<std::size_t>(v)]) free_index[static_cast<std::size_t>(v)] = free_count++;
  TriangleMesh layer;
  layer.F = planar.triangles;
  layer.V = position;
  if (free_count == 0) return layer;

  // ∂E/∂q_i = 0 (Eq. 9): K_ff q_f = -K_fb q_b, for x, y and z at once.
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(free_count, 3);
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const int r = free_index[static_cast<std::size_t>(it.row())], c = free_index[static_cast<std::size_t>(col)];
      if (r < 0) continue;
      if (c >= 0)
        t.emplace_back(r, c, it.value());
      else
        rhs.row(r) -= it.value() * position.row(col);
    }
  Eigen::SparseMatrix<double> A(free_count, free_count);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) throw std::runtime_error("harmonic_layer: the Laplacian could not be factorised");
  const Eigen::MatrixXd q = solver.solve(rhs);
  for (Eigen::Index v = 0; v < n; ++v)
    if (free_index[static_cast<std::size_t>(v)] >= 0) layer.V.row(v) = q.row(free_index[static_cast<std::size_t>(v)]);
  return layer;
}

}  // namespace isolayer::harmonic
