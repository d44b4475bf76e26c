#include "heat_geodesics.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cotmatrix.h"
#include "intrinsic_delaunay.h"
#include "mesh_geometry.h"

namespace isolayer {
namespace {

// Restricts a symmetric matrix to the free vertices (free_index[i] >= 0), and returns the
// coupling column A_fs · 1 for unit values on the fixed ones.
void restrict(const Eigen::SparseMatrix<double>& A, const std::vector<int>& free_index, int free_count,
              Eigen::SparseMatrix<double>& A_ff, Eigen::VectorXd& coupling) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(A.nonZeros()));
  coupling = Eigen::VectorXd::Zero(free_count);
  for (int col = 0; col < A.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, col); it; ++it) {
      const int r = free_index[static_cast<std::size_t>(it.row())], c = free_index[static_cast<std::size_t>(col)];
      if (r >= 0 && c >= 0)
        t.emplace_back(r, c, it.value());
      else if (r >= 0)
        coupling(r) += it.value();
    }
  A_ff.resize(free_count, free_count);
  A_ff.setFromTriplets(t.begin(), t.end());
}

// The integrated divergence per vertex of X = sign · ∇f / |∇f| (one unit vector per face),
// each face laid out in its own plane from its lengths, so it serves an intrinsic
// triangulation as well as the mesh's own.
Eigen::VectorXd normalized_gradient_divergence(const IntrinsicTriangulation& m, Eigen::Index n,
                                               const Eigen::VectorXd& f, double sign) {
  Eigen::VectorXd div = Eigen::VectorXd::Zero(n);
  for (Eigen::Index face = 0; face < m.F.rows(); ++face) {
    if (!(intrinsic_area(m, face) > 0)) continue;
    const int idx[3] = {m.F(face, 0), m.F(face, 1), m.F(face, 2)};
    const double l0 = m.L(face, 0), l1 = m.L(face, 1), l2 = m.L(face, 2);
    const double x = (l1 * l1 + l2 * l2 - l0 * l0) / (2 * l2);
    const Eigen::Vector2d p[3] = {{0, 0}, {l2, 0}, {x, std::sqrt(std::max(0.0, l1 * l1 - x * x))}};
    Eigen::Vector2d grad = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e = p[(k + 2) % 3] - p[(k + 1) % 3];
      grad += f(idx[k]) * Eigen::Vector2d(-e.y(), e.x());  // N × e, the face counter-clockwise
    }
    const double g = grad.norm();
    if (g <= 0) continue;
    const Eigen::Vector2d X = sign * grad / g;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      // cot of the angles opposite e1 (at corner k+2) and e2 (at corner k+1)
      div(idx[k]) += 0.5 * (intrinsic_cot(m, face, (k + 2) % 3) * e1.dot(X) + intrinsic_cot(m, face, (k + 1) % 3) * e2.dot(X));
    }
  }
  return div;
}

}  // namespace

Eigen::VectorXd heat_geodesics(const TriangleMesh& m, const std::vector<int>& sources,
                               const HeatGeodesicsOptions& options) {
  const Eigen::Index n = m.V.rows();
  if (sources.empty()) throw std::invalid_argument("heat_geodesics: no source vertices");
  std::vector<int> free_index(static_cast<std::size_t>(n), 0);
  for (int s : sources) free_index.at(static_cast<std::size_t>(s)) = -1;
  int free_count = 0;
  for (auto& f : free_index)
    if (f == 0) f = free_count++;
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(n);
  if (free_count == 0) return phi;

  const IntrinsicTriangulation tri = options.intrinsic_delaunay ? intrinsic_delaunay(m) : intrinsic_triangulation(m);
  const Eigen::SparseMatrix<double> K = cotmatrix(tri, n);
  const Eigen::VectorXd M = lumped_mass(tri, n);
  const double h = mean_edge_length(m);
  const double t = options.time_factor * h * h;

  // Heat flow for time t, one backward Euler step: (M + tK) u = 0 with u = 1 on the sources.
  Eigen::SparseMatrix<double> heat = t * K;
  for (Eigen::Index i = 0; i < n; ++i) heat.coeffRef(i, i) += M(i);
  Eigen::SparseMatrix<double> heat_ff, poisson_ff;
  Eigen::VectorXd heat_coupling, unused;
  restrict(heat, free_index, free_count, heat_ff, heat_coupling);
  restrict(K, free_index, free_count, poisson_ff, unused);

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  solver.analyzePattern(heat_ff);  // K_ff has the same pattern: the analysis serves both
  solver.factorize(heat_ff);
  if (solver.info() != Eigen::Success) throw std::runtime_error("heat_geodesics: heat factorisation failed");
  const Eigen::VectorXd u_free = solver.solve(-heat_coupling);
  Eigen::VectorXd u = Eigen::VectorXd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (free_index[static_cast<std::size_t>(i)] >= 0) u(i) = u_free(free_index[static_cast<std::size_t>(i)]);

  Eigen::VectorXd div = normalized_gradient_divergence(tri, n, u, -1.0);
  // Poisson: K φ = -div with φ = 0 on the sources (the constant fixed by the whole set).
  solver.factorize(poisson_ff);
  if (solver.info() != Eigen::Success) throw std::runtime_error("heat_geodesics: Poisson factorisation failed");
  Eigen::VectorXd rhs(free_count);
  const auto solve_poisson = [&](const Eigen::VectorXd& divergence) {
    for (Eigen::Index i = 0; i < n; ++i)
      if (free_index[static_cast<std::size_t>(i)] >= 0) rhs(free_index[static_cast<std::size_t>(i)]) = -divergence(i);
    const Eigen::VectorXd phi_free = solver.solve(rhs);
    for (Eigen::Index i = 0; i < n; ++i)
      if (free_index[static_cast<std::size_t>(i)] >= 0) phi(i) = phi_free(free_index[static_cast<std::size_t>(i)]);
  };
  solve_poisson(div);
  // Refinement: the Poisson fit of a unit field whose direction is noisy (irregular
  // triangles) shortens it, so δ* comes out a few per cent short. Normalising ∇φ and
  // integrating again removes most of that bias; each pass reuses the factorisation.
  for (int k = 0; k < options.refinements; ++k) solve_poisson(normalized_gradient_divergence(tri, n, phi, 1.0));
  return phi;
}

}  // namespace isolayer
