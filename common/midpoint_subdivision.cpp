#include "midpoint_subdivision.h"

#include <map>
#include <stdexcept>
#include <utility>

namespace isolayer {

Subdivision midpoint_subdivision(const TriangleMesh& mesh) {
  Subdivision s;
  const Eigen::Index n = mesh.V.rows();
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index v = 0; v < n; ++v) {
    points.push_back(mesh.V.row(v).transpose());
    s.parents.push_back({static_cast<int>(v), static_cast<int>(v)});
  }
  std::map<std::pair<int, int>, int> midpoint;
  const auto middle = [&](int a, int b) {
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    auto [it, inserted] = midpoint.emplace(key, static_cast<int>(points.size()));
    if (inserted) {
      points.push_back(0.5 * (mesh.V.row(a) + mesh.V.row(b)).transpose());
      s.parents.push_back({key.first, key.second});
    }
    return it->second;
  };
  s.mesh.F.resize(4 * mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
    s.mesh.F.row(4 * f) << a, ab, ca;
    s.mesh.F.row(4 * f + 1) << ab, b, bc;
    s.mesh.F.row(4 * f + 2) << ca, bc, c;
    s.mesh.F.row(4 * f + 3) << ab, bc, ca;
  }
  s.mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) s.mesh.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return s;
}

Points3 Subdivision::interpolate(const Points3& rows) const {
  Points3 out(static_cast<Eigen::Index>(parents.size()), 3);
  for (std::size_t i = 0; i < parents.size(); ++i) {
    const auto [a, b] = parents[i];
    if (a >= rows.rows() || b >= rows.rows()) throw std::invalid_argument("Subdivision::interpolate: one row per input vertex expected");
    out.row(static_cast<Eigen::Index>(i)) = 0.5 * (rows.row(a) + rows.row(b));
  }
  return out;
}

}  // namespace isolayer
