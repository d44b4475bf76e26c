// Lawson flips that make a planar triangulation Delaunay, keeping its polygon edges
// (used after the paper's advancing front, Section 2.2: "we further perform a Delaunay
// refinement on the triangulation").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "advancing_front.h"
#include "planar_predicates.h"

namespace isolayer::fill {
namespace {

using namespace planar;
constexpr double kPi = std::numbers::pi;

std::uint64_t directed_key(int u, int v) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
}
std::uint64_t undirected_key(int u, int v) { return directed_key(std::min(u, v), std::max(u, v)); }

// The polygon's edges: consecutive boundary vertices of each loop, ordered by (edge, t).
std::unordered_set<std::uint64_t> polygon_edges(const PlanarMesh& mesh) {
  std::vector<std::vector<std::pair<std::pair<int, double>, int>>> loops;
  for (std::size_t v = 0; v < mesh.boundary_source.size(); ++v) {
    const auto& s = mesh.boundary_source[v];
    if (s.loop < 0) continue;
    if (loops.size() <= static_cast<std::size_t>(s.loop)) loops.resize(static_cast<std::size_t>(s.loop) + 1);
    loops[static_cast<std::size_t>(s.loop)].push_back({{s.edge, s.t}, static_cast<int>(v)});
  }
  std::unordered_set<std::uint64_t> edges;
  for (auto& loop : loops) {
    std::sort(loop.begin(), loop.end());
    for (std::size_t i = 0; loop.size() > 1 && i < loop.size(); ++i)
      edges.insert(undirected_key(loop[i].second, loop[(i + 1) % loop.size()].second));
  }
  return edges;
}

// The angle at w of triangle u v w.
double angle_at(const Vec2& w, const Vec2& u, const Vec2& v) {
  const Vec2 a = u - w, b = v - w;
  return std::atan2(std::abs(cross(a, b)), a.dot(b));
}

// Lawson's flip algorithm on a triangle-adjacency structure: a stack of edges to examine,
// each flip examining again the four edges around it.
class Flipper {
 public:
  explicit Flipper(PlanarMesh& mesh) : T_(mesh.triangles), V_(mesh.vertices), fixed_(polygon_edges(mesh)) {
    build_adjacency();
  }

  void run() {
    std::vector<Side> stack;
    for (int t = 0; t < triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) stack.push_back({t, k, corner(t, k), corner(t, k + 1)});
    const double n = static_cast<double>(triangle_count());
    const double cap = 1000 + 200 * n + 0.5 * n * n;  // Lawson needs O(n²) flips at worst
    double flips = 0;
    while (!stack.empty()) {
      const Side e = stack.back();
      stack.pop_back();
      if (corner(e.t, e.k) != e.u || corner(e.t, e.k + 1) != e.v) continue;  // moved by a flip since
      if (!illegal(e.t, e.k)) continue;
      flip(e.t, e.k, stack);
      if (++flips > cap) throw std::runtime_error("make_delaunay: edge flips do not converge");
    }
  }

 private:
  struct Side {  // side k of triangle t, from corner k (u) to corner k + 1 (v)
    int t, k, u, v;
  };

  int triangle_count() const { return static_cast<int>(T_.rows()); }
  int corner(int t, int k) const { return T_(t, k % 3); }
  Vec2 point(int v) const { return V_.row(v).transpose(); }

  // neighbour_[3t + k]: the triangle across side k of t, or -1 on the mesh's boundary.
  void build_adjacency() {
    struct Entry {
      std::uint64_t key;
      int t, k;
    };
    std::vector<Entry> sides;
    for (int t = 0; t < triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) sides.push_back({undirected_key(corner(t, k), corner(t, k + 1)), t, k});
    std::sort(sides.begin(), sides.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
    neighbour_.assign(sides.size(), -1);
    for (std::size_t i = 0; i < sides.size();) {
      std::size_t j = i;
      while (j < sides.size() && sides[j].key == sides[i].key) ++j;
      if (j - i > 2) throw std::invalid_argument("make_delaunay: an edge is shared by more than two triangles");
      if (j - i == 2) {
        neighbour_[3 * sides[i].t + sides[i].k] = sides[i + 1].t;
        neighbour_[3 * sides[i + 1].t + sides[i + 1].k] = sides[i].t;
      }
      i = j;
    }
  }

  // The side of triangle t that runs from u to v.
  int side_of(int t, int u, int v) const {
    for (int k = 0; k < 3; ++k)
      if (corner(t, k) == u && corner(t, k + 1) == v) return k;
    return -1;
  }

  // Side k of t is interior, not a polygon edge, and the angles opposite it sum to more than
  // π (the local Delaunay test fails), with the two triangles forming a convex quad.
  bool illegal(int t1, int k1) const {
    const int t2 = neighbour_[3 * t1 + k1];
    if (t2 < 0) return false;
    const int u = corner(t1, k1), v = corner(t1, k1 + 1), w = corner(t1, k1 + 2);
    const int k2 = side_of(t2, v, u);
    if (k2 < 0) return false;  // inconsistently oriented neighbours: leave them
    const int x = corner(t2, k2 + 2);
    const Vec2 pu = point(u), pv = point(v), pw = point(w), px = point(x);
    if (angle_at(pw, pu, pv) + angle_at(px, pu, pv) <= kPi + 1e-12) return false;
    if (!(orient(pw, pu, px) > 0 && orient(px, pv, pw) > 0)) return false;
    return !fixed_.count(undirected_key(u, v));
  }

  // Replaces u–v, shared by t1 = (u, v, w) and t2 = (v, u, x), with w–x: t1 = (w, u, x),
  // t2 = (x, v, w); the triangles across the outer sides are relinked.
  void flip(int t1, int k1, std::vector<Side>& stack) {
    const int t2 = neighbour_[3 * t1 + k1];
    const int u = corner(t1, k1), v = corner(t1, k1 + 1), w = corner(t1, k1 + 2);
    const int k2 = side_of(t2, v, u);
    const int x = corner(t2, k2 + 2);
    const int across_vw = neighbour_[3 * t1 + (k1 + 1) % 3], across_wu = neighbour_[3 * t1 + (k1 + 2) % 3];
    const int across_ux = neighbour_[3 * t2 + (k2 + 1) % 3], across_xv = neighbour_[3 * t2 + (k2 + 2) % 3];
    T_.row(t1) << w, u, x;
    T_.row(t2) << x, v, w;
    set_neighbours(t1, {across_wu, across_ux, t2});
    set_neighbours(t2, {across_xv, across_vw, t1});
    relink(across_ux, t2, t1);
    relink(across_vw, t1, t2);
    stack.insert(stack.end(), {{t1, 0, w, u}, {t1, 1, u, x}, {t2, 0, x, v}, {t2, 1, v, w}});
  }

  void set_neighbours(int t, const std::array<int, 3>& n) {
    for (int k = 0; k < 3; ++k) neighbour_[3 * t + k] = n[k];
  }

  // Triangle t, which bordered `from`, now borders `to` across the same side.
  void relink(int t, int from, int to) {
    if (t < 0) return;
    for (int k = 0; k < 3; ++k)
      if (neighbour_[3 * t + k] == from) neighbour_[3 * t + k] = to;
  }

  Triangles& T_;
  const Points2& V_;
  std::unordered_set<std::uint64_t> fixed_;
  std::vector<int> neighbour_;
};

}  // namespace

void make_delaunay(PlanarMesh& mesh) { Flipper(mesh).run(); }

}  // namespace isolayer::fill
