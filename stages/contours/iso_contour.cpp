#include "iso_contour.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>

namespace isolayer::contours {

double ContourLoop::length() const {
  double s = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) s += (points.row((i + 1) % points.rows()) - points.row(i)).norm();
  return s;
}

MeshEdges mesh_edges(const TriangleMesh& m) {
  MeshEdges e;
  e.of_face.resize(m.F.rows(), 3);
  std::map<std::array<int, 2>, int> id;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      const std::array<int, 2> key = {std::min(a, b), std::max(a, b)};
      auto [it, inserted] = id.emplace(key, static_cast<int>(e.vertices.size()));
      if (inserted) e.vertices.push_back(key);
      e.of_face(f, k) = it->second;
    }
  return e;
}

namespace {

// Union-find over vertices on one side of the level, joined by edges within that side.
std::vector<int> side_components(const MeshEdges& edges, const std::vector<char>& above, bool side, int n) {
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  for (const auto& [a, b] : edges.vertices)
    if (above[static_cast<std::size_t>(a)] == side && above[static_cast<std::size_t>(b)] == side) {
      const int ra = find(a), rb = find(b);
      if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
  // Components numbered by their smallest vertex, in increasing order.
  std::vector<int> label(static_cast<std::size_t>(n), -1), of_root(static_cast<std::size_t>(n), -1);
  int count = 0;
  for (int v = 0; v < n; ++v) {
    if (above[static_cast<std::size_t>(v)] != side) continue;
    int& l = of_root[static_cast<std::size_t>(find(v))];
    if (l < 0) l = count++;
    label[static_cast<std::size_t>(v)] = l;
  }
  return label;
}

}  // namespace

IsoContour iso_contour(const TriangleMesh& m, const MeshEdges& edges, const Eigen::VectorXd& values,
                       const Points3& normals, double level) {
  const int n = static_cast<int>(m.V.rows());
  IsoContour out;
  out.level = level;
  std::vector<char> above(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) above[static_cast<std::size_t>(v)] = values(v) >= level;

  // In each crossed face the segment runs from its above->below side to its below->above
  // side (counter-clockwise order), which leaves the part above on the left.
  std::vector<int> next(edges.vertices.size(), -1);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    int leaving = -1, entering = -1;
    for (int k = 0; k < 3; ++k) {
      const bool a = above[static_cast<std::size_t>(m.F(f, k))], b = above[static_cast<std::size_t>(m.F(f, (k + 1) % 3))];
      if (a && !b) leaving = edges.of_face(f, k);
      if (!a && b) entering = edges.of_face(f, k);
    }
    if (leaving < 0) continue;
    if (next[static_cast<std::size_t>(leaving)] >= 0) throw std::runtime_error("iso_contour: the mesh is not manifold");
    next[static_cast<std::size_t>(leaving)] = entering;
  }

  std::vector<char> used(edges.vertices.size(), 0);
  for (std::size_t start = 0; start < next.size(); ++start) {
    if (next[start] < 0 || used[start]) continue;
    std::vector<Eigen::RowVector3d> pts, nrm;
    ContourLoop loop;
    for (int e = static_cast<int>(start); !used[static_cast<std::size_t>(e)]; e = next[static_cast<std::size_t>(e)]) {
      if (e < 0) throw std::runtime_error("iso_contour: an open contour (the mesh is not closed)");
      used[static_cast<std::size_t>(e)] = 1;
      auto [a, b] = edges.vertices[static_cast<std::size_t>(e)];
      if (above[static_cast<std::size_t>(a)]) std::swap(a, b);  // a below, b above
      // Eq. 5; t in (0, 1] since values(a) < level <= values(b).
      const double t = (level - values(a)) / (values(b) - values(a));
      // At t = 1 the point is vertex b itself, bit for bit, so that the edges around a vertex
      // the level runs through all give the same point.
      const Eigen::RowVector3d p = t == 1.0 ? Eigen::RowVector3d(m.V.row(b)) : Eigen::RowVector3d(m.V.row(a) + t * (m.V.row(b) - m.V.row(a)));
      if (!pts.empty() && p == pts.back()) continue;  // the level runs through vertex b
      pts.push_back(p);
      nrm.push_back((normals.row(a) + t * (normals.row(b) - normals.row(a))).normalized());
      loop.edges.push_back({a, b});
    }
    if (pts.size() > 1 && pts.front() == pts.back()) {
      pts.pop_back();
      nrm.pop_back();
      loop.edges.pop_back();
    }
    loop.points.resize(static_cast<Eigen::Index>(pts.size()), 3);
    loop.normals.resize(static_cast<Eigen::Index>(pts.size()), 3);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      loop.points.row(static_cast<Eigen::Index>(i)) = pts[i];
      loop.normals.row(static_cast<Eigen::Index>(i)) = nrm[i];
    }
    if (loop.points.rows() >= 3)
      out.loops.push_back(std::move(loop));
    else
      ++out.point_loops;
  }
  return out;
}

void assign_components(IsoContour& c, const MeshEdges& edges, const Eigen::VectorXd& values) {
  const int n = static_cast<int>(values.size());
  std::vector<char> above(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) above[static_cast<std::size_t>(v)] = values(v) >= c.level;
  c.above_component_of_vertex = side_components(edges, above, true, n);
  c.below_component_of_vertex = side_components(edges, above, false, n);
  for (auto& loop : c.loops) {
    loop.above_component = c.above_component_of_vertex[static_cast<std::size_t>(loop.edges.front()[1])];
    loop.below_component = c.below_component_of_vertex[static_cast<std::size_t>(loop.edges.front()[0])];
  }
}

}  // namespace isolayer::contours
