#include "flatten.h"

#include "segment_grid.h"

#include <algorithm>
#include <cmath>
#include <complex>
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


// Arc length (along the chords) at each point of a closed 3D loop; `perimeter` the total.
std::vector<double> chord_arc_length(const Points3& loop, double& perimeter) {
  std::vector<double> s(static_cast<std::size_t>(loop.rows()));
  perimeter = 0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) {
    s[static_cast<std::size_t>(i)] = perimeter;
    perimeter += (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
  }
  return s;
}

// The loop's points on a circle at angles proportional to their arc length (injective: the
// angles increase strictly), from angle `phase`, counter-clockwise or clockwise.
Points2 circle_by_arc_length(const std::vector<double>& s, double perimeter, const Eigen::Vector2d& centre, double radius,
                             double phase, bool clockwise) {
  Points2 p(static_cast<Eigen::Index>(s.size()), 2);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double a = phase + (clockwise ? -1 : 1) * 2 * std::numbers::pi * s[i] / perimeter;
    p.row(static_cast<Eigen::Index>(i)) << centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a);
  }
  return p;
}

// Where a point of a hole falls in the outer loop's disk: the inverse-distance (Shepard)
// combination of the outer points' circle images, a convex combination, so strictly inside
// the circle's polygon; near a stretch of the loop it falls near that stretch's image. The
// distance counts what lies off the hole's own plane (normal n) kOffPlane times over: on a
// sheet folded over itself the other layer of the fold is near in space but far on the
// sheet, and it is off the plane the hole lies in.
// (Weights 1/d², off-plane distance ×10: of 1/d² and 1/d³ by ×1, ×4 and ×10, the choice
// with the fewest folds and the best 3D triangles on the folded test plates.)
constexpr double kOffPlane = 10, kPower = 2;
Eigen::Vector2d disk_image(const Eigen::Vector3d& x, const Eigen::Vector3d& n, const Points3& outer, const Points2& circle) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0;
  for (Eigen::Index i = 0; i < outer.rows(); ++i) {
    const Eigen::Vector3d d = outer.row(i).transpose() - x;
    const double off = d.dot(n), d2 = d.squaredNorm() + (kOffPlane * kOffPlane - 1) * off * off;
    if (d2 == 0) return circle.row(i).transpose();
    const double w = std::pow(d2, -0.5 * kPower);
    sum += w * circle.row(i).transpose();
    total += w;
  }
  return sum / total;
}


struct Disc {
  Eigen::Vector2d centre;
  double radius;
};

// Moves the discs (holes) until each lies inside the circle of radius R about the origin and
// apart from the others, with at least `gap` to spare everywhere: Gauss-Seidel projections
// onto the violated constraints, in a fixed order (deterministic). False if they do not fit
// within the iterations.
bool separate(std::vector<Disc>& discs, double R, double gap) {
  const auto inside = [&](Disc& d) {
    const double room = R - d.radius - gap;
    if (room <= 0) return false;
    if (const double n = d.centre.norm(); n > room) d.centre *= room / n;
    return true;
  };
  for (int iteration = 0; iteration < 500; ++iteration) {
    bool overlap = false;
    for (Disc& d : discs)
      if (!inside(d)) return false;
    for (std::size_t i = 0; i < discs.size(); ++i)
      for (std::size_t j = i + 1; j < discs.size(); ++j) {
        Eigen::Vector2d u = discs[j].centre - discs[i].centre;
        const double need = discs[i].radius + discs[j].radius + gap, dist = u.norm();
        if (dist >= need) continue;
        overlap = true;
        // Coincident centres: part them along a direction fixed by the pair's indices.
        const double a = static_cast<double>(i * 7 + j * 13);
        u = dist > 1e-12 * need ? Eigen::Vector2d(u / dist) : Eigen::Vector2d(std::cos(a), std::sin(a));
        const double push = 0.5 * (need - dist) * 1.01;  // a little over, so the loop ends
        discs[i].centre -= push * u;
        discs[j].centre += push * u;
      }
    if (!overlap) return true;  // nothing moved since the discs were brought inside
  }
  return false;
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

  // The loops' points are evenly spaced by arc length: the outer loop goes to a circle of the
  // same perimeter at angles proportional to arc length (counter-clockwise, as the outer
  // loop must be), so boundary edges keep their 3D length and the Delaunay target edge its
  // meaning.
  const Points3& outer = loops.front();
  double perimeter = 0;
  const std::vector<double> s = chord_arc_length(outer, perimeter);
  const double R = perimeter / (2 * std::numbers::pi);
  out.polygon.loops.front() = circle_by_arc_length(s, perimeter, Eigen::Vector2d::Zero(), R, 0, false);
  out.method = Flattening::CircleMap;
  if (loops.size() == 1) return out;

  // Holes: circles of their own perimeter, clockwise, centred at their centroid's image and
  // turned so that their points face their own images (the circular mean of the angle each
  // point would need), so a hole's side near a stretch of the outer loop faces that stretch.
  out.method = Flattening::HoledDiskMap;
  const Points2& circle = out.polygon.loops.front();
  const std::size_t holes = loops.size() - 1;
  std::vector<Disc> placed(holes);
  std::vector<std::vector<double>> hole_s(holes);
  std::vector<double> hole_perimeter(holes), phase(holes);
  double spacing = perimeter, points = static_cast<double>(outer.rows());
  for (std::size_t h = 0; h < holes; ++h) {
    const Points3& loop = loops[h + 1];
    hole_s[h] = chord_arc_length(loop, hole_perimeter[h]);
    spacing += hole_perimeter[h], points += static_cast<double>(loop.rows());
    const PrincipalFrame own_frame = principal_frame(loop);
    placed[h] = {disk_image(own_frame.centroid, own_frame.dp, outer, circle), hole_perimeter[h] / (2 * std::numbers::pi)};
    std::complex<double> turn = 0;
    for (Eigen::Index i = 0; i < loop.rows(); ++i) {
      const Eigen::Vector2d d = disk_image(loop.row(i).transpose(), own_frame.dp, outer, circle) - placed[h].centre;
      const double own = -2 * std::numbers::pi * hole_s[h][static_cast<std::size_t>(i)] / hole_perimeter[h];
      if (d.norm() > 0) turn += std::polar(1.0, std::atan2(d.y(), d.x()) - own);
    }
    phase[h] = std::abs(turn) > 0 ? std::arg(turn) : 0;
  }
  spacing /= points;
  // Make room: push the holes apart and inside by a point spacing (so at least a triangle
  // fits between two loops), shrinking them all together only when they do not fit.
  for (double scale = 1; scale > 1e-3; scale *= 0.85) {
    std::vector<Disc> discs = placed;
    for (Disc& d : discs) d.radius *= scale;
    if (!separate(discs, R, spacing)) continue;
    for (std::size_t h = 0; h < holes; ++h)
      out.polygon.loops[h + 1] = circle_by_arc_length(hole_s[h], hole_perimeter[h], discs[h].centre, discs[h].radius, phase[h], true);
    if (!is_valid_polygon(out.polygon)) continue;
    out.hole_scale = scale;
    return out;
  }
  throw std::runtime_error("the projection of a patch with " + std::to_string(holes) +
                           " holes along its PCA direction is not simple, and its holes could not be placed inside the disk map of its outer loop");
}

}  // namespace isolayer::fill
