#include "intrinsic_delaunay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace isolayer {
namespace {

// Heron's formula in Kahan's stable ordering (a >= b >= c).
double heron(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double s = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return s > 0 ? 0.25 * std::sqrt(s) : 0.0;
}

// cot of the angle opposite side a in a triangle with sides a, b, c: (b² + c² - a²) / 4A.
double cot_opposite(double a, double b, double c) {
  const double area = heron(a, b, c);
  return area > 0 ? (b * b + c * c - a * a) / (4 * area) : 0.0;
}

struct Side {
  int face = -1, corner = -1;  // the face and the corner opposite the edge
};

// Per edge its (up to) two sides, and per face corner the edge opposite it.
struct Connectivity {
  std::vector<std::array<Side, 2>> sides;
  std::vector<std::array<int, 3>> edge_of;  // face -> edge opposite each corner
};

Connectivity connect(const Faces& F) {
  Connectivity c;
  c.edge_of.resize(static_cast<std::size_t>(F.rows()));
  std::map<std::pair<int, int>, int> id;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      const auto [it, fresh] = id.try_emplace({std::min(a, b), std::max(a, b)}, static_cast<int>(c.sides.size()));
      if (fresh) c.sides.push_back({});
      auto& s = c.sides[static_cast<std::size_t>(it->second)];
      const int slot = s[0].face < 0 ? 0 : s[1].face < 0 ? 1 : -1;
      if (slot < 0)
        throw std::invalid_argument("intrinsic_triangulation: edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                    ") is shared by more than two faces");
      s[static_cast<std::size_t>(slot)] = {static_cast<int>(f), k};
      c.edge_of[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)] = it->second;
    }
  return c;
}

}  // namespace

double intrinsic_area(const IntrinsicTriangulation& t, Eigen::Index f) { return heron(t.L(f, 0), t.L(f, 1), t.L(f, 2)); }

double intrinsic_cot(const IntrinsicTriangulation& t, Eigen::Index f, int c) {
  return cot_opposite(t.L(f, c), t.L(f, (c + 1) % 3), t.L(f, (c + 2) % 3));
}

IntrinsicTriangulation intrinsic_triangulation(const TriangleMesh& m) {
  IntrinsicTriangulation t;
  t.F = m.F;
  t.L.resize(m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) t.L(f, k) = (m.V.row(m.F(f, (k + 1) % 3)) - m.V.row(m.F(f, (k + 2) % 3))).norm();
  (void)connect(t.F);  // rejects non-manifold edges
  return t;
}

IntrinsicTriangulation intrinsic_delaunay(const TriangleMesh& m) {
  IntrinsicTriangulation t = intrinsic_triangulation(m);
  Connectivity c = connect(t.F);
  const std::size_t edges = c.sides.size();
  std::vector<char> queued(edges, 1);
  std::deque<int> queue;
  for (std::size_t e = 0; e < edges; ++e) queue.push_back(static_cast<int>(e));
  // The tolerance keeps rounding from flipping an edge of a cocircular quad back and forth.
  constexpr double tolerance = 1e-12;
  while (!queue.empty()) {
    const int e = queue.front();
    queue.pop_front();
    queued[static_cast<std::size_t>(e)] = 0;
    const auto [s0, s1] = c.sides[static_cast<std::size_t>(e)];
    if (s0.face < 0 || s1.face < 0 || s0.face == s1.face) continue;  // boundary edge (or a face folded onto itself)
    const int f0 = s0.face, f1 = s1.face, c0 = s0.corner, c1 = s1.corner;
    if (intrinsic_area(t, f0) <= 0 || intrinsic_area(t, f1) <= 0) continue;
    if (intrinsic_cot(t, f0, c0) + intrinsic_cot(t, f1, c1) >= -tolerance) continue;  // locally Delaunay
    // f0 = (k, i, j) from corner c0, f1 = (l, j, i) from corner c1; the quad is i, l, j, k.
    const int k = t.F(f0, c0), i = t.F(f0, (c0 + 1) % 3), j = t.F(f0, (c0 + 2) % 3), l = t.F(f1, c1);
    if (k == l) continue;  // the two faces share a second edge: the flip would fold them onto one another
    const double l_ij = t.L(f0, c0), l_jk = t.L(f0, (c0 + 1) % 3), l_ki = t.L(f0, (c0 + 2) % 3);
    const double l_il = t.L(f1, (c1 + 1) % 3), l_lj = t.L(f1, (c1 + 2) % 3);
    const int e_jk = c.edge_of[f0][(c0 + 1) % 3], e_ki = c.edge_of[f0][(c0 + 2) % 3];
    const int e_il = c.edge_of[f1][(c1 + 1) % 3], e_lj = c.edge_of[f1][(c1 + 2) % 3];
    // The new diagonal k-l in the planar unfolding of the two faces along i-j.
    const double xk = (l_ki * l_ki + l_ij * l_ij - l_jk * l_jk) / (2 * l_ij);
    const double yk = std::sqrt(std::max(0.0, l_ki * l_ki - xk * xk));
    const double xl = (l_il * l_il + l_ij * l_ij - l_lj * l_lj) / (2 * l_ij);
    const double yl = -std::sqrt(std::max(0.0, l_il * l_il - xl * xl));
    const double l_kl = std::hypot(xk - xl, yk - yl);
    // New faces (i, l, k) and (l, j, k), corner 0 first; edge_of follows the corners.
    t.F.row(f0) << i, l, k;
    t.L.row(f0) << l_kl, l_ki, l_il;
    c.edge_of[f0] = {e, e_ki, e_il};
    t.F.row(f1) << l, j, k;
    t.L.row(f1) << l_jk, l_kl, l_lj;
    c.edge_of[f1] = {e_jk, e, e_lj};
    const auto move = [&](int edge, int from_face, int from_corner, int to_face, int to_corner) {
      for (Side& s : c.sides[static_cast<std::size_t>(edge)])
        if (s.face == from_face && s.corner == from_corner) {
          s = {to_face, to_corner};
          return;
        }
    };
    c.sides[static_cast<std::size_t>(e)] = {Side{f0, 0}, Side{f1, 1}};
    move(e_ki, f0, (c0 + 2) % 3, f0, 1);
    move(e_il, f1, (c1 + 1) % 3, f0, 2);
    move(e_jk, f0, (c0 + 1) % 3, f1, 0);
    move(e_lj, f1, (c1 + 2) % 3, f1, 2);
    ++t.flips;
    for (int n : {e_jk, e_ki, e_il, e_lj})
      if (!queued[static_cast<std::size_t>(n)]) {
        queued[static_cast<std::size_t>(n)] = 1;
        queue.push_back(n);
      }
  }
  return t;
}

}  // namespace isolayer
