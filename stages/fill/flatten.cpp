#include "flatten.h"

#include "segment_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace isolayer::fill {
namespace {

double signed_area(const Points2& p) {
  double a = 0;
  for (Eigen::Index i = 0, n = p.rows(); i < n; ++i) a += p(i, 0) * p((i + 1) % n, 1) - p((i + 1) % n, 0) * p(i, 1);
  return 0.5 * a;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Proper or touching intersection of segments ab and cd.
bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  const auto on = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r, double c) {
    return c == 0 && std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4);
}

bool point_inside(const Points2& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (Eigen::Index i = 0, j = poly.rows() - 1; i < poly.rows(); j = i++) {
    const double yi = poly(i, 1), yj = poly(j, 1);
    if ((yi > p.y()) != (yj > p.y()) && p.x() < (poly(j, 0) - poly(i, 0)) * (p.y() - yi) / (yj - yi) + poly(i, 0)) in = !in;
  }
  return in;
}

}  // namespace

bool is_valid_polygon(const PolygonWithHoles& poly) {
  if (poly.loops.empty()) return false;
  for (std::size_t l = 0; l < poly.loops.size(); ++l) {
    if (poly.loops[l].rows() < 3) return false;
    const double a = signed_area(poly.loops[l]);
    if (l == 0 ? !(a > 0) : !(a < 0)) return false;
  }
  // Every pair of non-adjacent edges that come near each other, within and across loops
  // (bucketed in a grid of about an edge's length, at most 256 cells a side, so the check
  // stays about linear in the edges).
  struct Edge {
    Eigen::Vector2d a, b;
    std::size_t loop;
    Eigen::Index i, n;
  };
  std::vector<Edge> edges;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  double length = 0;
  for (std::size_t l = 0; l < poly.loops.size(); ++l) {
    const Points2& p = poly.loops[l];
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      edges.push_back({p.row(i), p.row((i + 1) % p.rows()), l, i, p.rows()});
      lo = lo.cwiseMin(edges.back().a), hi = hi.cwiseMax(edges.back().a);
      length += (edges.back().b - edges.back().a).norm();
    }
  }
  if (!lo.allFinite() || !hi.allFinite()) return false;
  const double extent = (hi - lo).maxCoeff();
  const double cell = std::max({length / static_cast<double>(edges.size()), extent / 256, 1e-12});
  planar::SegmentGrid grid(lo, hi, cell);
  for (std::size_t x = 0; x < edges.size(); ++x) grid.insert(static_cast<int>(x), edges[x].a, edges[x].b);
  for (std::size_t x = 0; x < edges.size(); ++x) {
    const Edge& e = edges[x];
    for (const int other : grid.near(e.a.cwiseMin(e.b), e.a.cwiseMax(e.b))) {
      const std::size_t y = static_cast<std::size_t>(other);
      if (y <= x) continue;
      const Edge& f = edges[y];
      if (e.loop == f.loop && (f.i == (e.i + 1) % e.n || e.i == (f.i + 1) % f.n)) continue;  // neighbours share a point
      if (segments_meet(e.a, e.b, f.a, f.b)) return false;
    }
  }
  for (std::size_t h = 1; h < poly.loops.size(); ++h) {
    const Eigen::Vector2d p = poly.loops[h].row(0);
    if (!point_inside(poly.loops[0], p)) return false;
    for (std::size_t k = 1; k < poly.loops.size(); ++k)
      if (k != h && point_inside(poly.loops[k], p)) return false;
  }
  return true;
}

FlatPatch flatten(const std::vector<Points3>& loops, const PrincipalFrame& frame) {
  FlatPatch out;
  for (const Points3& loop : loops) {
    Points2 p(loop.rows(), 2);
    for (Eigen::Index i = 0; i < loop.rows(); ++i) p.row(i) = frame.project(loop.row(i).transpose()).transpose();
    out.polygon.loops.push_back(std::move(p));
  }
  if (is_valid_polygon(out.polygon)) return out;
  if (loops.size() > 1)
    throw std::runtime_error("the projection of a patch with " + std::to_string(loops.size() - 1) +
                             " holes along its PCA direction is not simple, and no injective flattening of such a patch is implemented");
  // The loop's points are evenly spaced by arc length: map them to a circle of the same
  // perimeter at equal angles (counter-clockwise, as the outer loop must be).
  const Points3& loop = loops.front();
  double perimeter = 0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) perimeter += (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
  const double r = perimeter / (2 * std::numbers::pi);
  Points2& p = out.polygon.loops.front();
  double s = 0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) {
    const double a = 2 * std::numbers::pi * s / perimeter;
    p.row(i) << r * std::cos(a), r * std::sin(a);
    s += (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
  }
  out.method = Flattening::CircleMap;
  return out;
}

}  // namespace isolayer::fill
