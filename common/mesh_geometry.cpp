#include "mesh_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace isolayer {
namespace {
Eigen::Vector3d corner(const TriangleMesh& m, Eigen::Index f, int k) { return m.V.row(m.F(f, k)).transpose(); }
}  // namespace

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> face_normals(const TriangleMesh& m) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> N(m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d n = (corner(m, f, 1) - corner(m, f, 0)).cross(corner(m, f, 2) - corner(m, f, 0));
    const double len = n.norm();
    N.row(f) = len > 0 ? Eigen::RowVector3d((n / len).transpose()) : Eigen::RowVector3d::Zero();
  }
  return N;
}

Eigen::VectorXd face_areas(const TriangleMesh& m) {
  Eigen::VectorXd A(m.F.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    A(f) = 0.5 * (corner(m, f, 1) - corner(m, f, 0)).cross(corner(m, f, 2) - corner(m, f, 0)).norm();
  return A;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(const TriangleMesh& m) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> N = Eigen::MatrixXd::Zero(m.V.rows(), 3);
  const auto FN = face_normals(m);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = corner(m, f, (k + 1) % 3) - corner(m, f, k);
      const Eigen::Vector3d b = corner(m, f, (k + 2) % 3) - corner(m, f, k);
      const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
      N.row(m.F(f, k)) += angle * FN.row(f);
    }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

double mean_edge_length(const TriangleMesh& m) {
  if (m.F.rows() == 0) return 0;
  double sum = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (corner(m, f, (k + 1) % 3) - corner(m, f, k)).norm();
  return sum / (3.0 * static_cast<double>(m.F.rows()));
}

double enclosed_volume(const TriangleMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) v += corner(m, f, 0).dot(corner(m, f, 1).cross(corner(m, f, 2)));
  return v / 6.0;
}

int genus(const TriangleMesh& m) {
  const long euler = static_cast<long>(m.V.rows()) - static_cast<long>(m.F.rows()) * 3 / 2 + static_cast<long>(m.F.rows());
  return static_cast<int>((2 - euler) / 2);
}

std::vector<bool> boundary_vertices(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<bool> on(static_cast<std::size_t>(m.V.rows()), false);
  for (const auto& [e, n] : uses)
    if (n == 1) on[static_cast<std::size_t>(e.first)] = on[static_cast<std::size_t>(e.second)] = true;
  return on;
}

Loops boundary_loops(const TriangleMesh& m, const std::vector<bool>& selected) {
  // Directed edges of selected faces; a boundary edge is one whose reverse is not among them.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    if (!selected[static_cast<std::size_t>(f)]) continue;
    for (int k = 0; k < 3; ++k) ++directed[{m.F(f, k), m.F(f, (k + 1) % 3)}];
  }
  std::map<int, int> next;  // boundary edge a -> b, oriented like its selected face
  for (const auto& [e, count] : directed) {
    if (directed.count({e.second, e.first})) continue;
    if (!next.emplace(e.first, e.second).second)
      throw std::runtime_error("boundary of the face set is not simple at vertex " + std::to_string(e.first));
  }
  Loops loops;
  std::map<int, bool> used;
  for (const auto& [start, _] : next) {  // increasing vertex index
    if (used[start]) continue;
    int v = start;
    do {
      used[v] = true;
      loops.data.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) throw std::runtime_error("open boundary chain at vertex " + std::to_string(v));
      v = it->second;
    } while (v != start);
    loops.offsets.push_back(static_cast<std::int64_t>(loops.data.size()));
  }
  return loops;
}

}  // namespace isolayer
